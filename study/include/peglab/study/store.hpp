#pragma once
// The results store of a suite: one SQLite file in which every finished unit of work is
// committed in one transaction together with its "done" mark, so a crash or Ctrl-C loses at
// most the units that were still going, and --resume knows exactly what is finished.
//
// The store knows no study: each study declares its tables (TableSpec: typed columns and a
// key), the store creates them, and every row a unit commits is checked against its
// table's declaration (every column named once, each value of the column's type) before it
// is inserted by column name.

#include <initializer_list>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace peglab {

/// A value for one column: NULL, integer, real or text.
using StoreValue = std::variant<std::monostate, long long, double, std::string>;
using StoreRow = std::vector<StoreValue>;

enum class ColumnType { integer, real, text };

struct Column {
  std::string name;
  ColumnType type = ColumnType::real;
};

/// A study's table as the store creates it.
struct TableSpec {
  std::string name;
  std::vector<Column> columns;     ///< in the order they are created and selected
  std::vector<std::string> key;    ///< the primary key's columns
  std::string create_sql() const;  ///< CREATE TABLE IF NOT EXISTS ...
  const Column* column(const std::string& name) const;
};

/// Values of one row by column name.
using NamedValues = std::vector<std::pair<std::string, StoreValue>>;

/// Rows for one table, written together with a unit. Values are given by column name;
/// the first row fixes the column order of the rest.
struct StoreRows {
  std::string table;
  std::vector<std::string> columns;  ///< the names of each row's values, in order
  std::vector<StoreRow> rows;

  StoreRows() = default;
  explicit StoreRows(std::string table_name) : table(std::move(table_name)) {}
  /// Appends a row, e.g. add({{"backend", b}, {"seed", 1LL}, {"cost", c}}). RunError if
  /// a later row names other columns than the first.
  void add(std::initializer_list<std::pair<const char*, StoreValue>> values);
  /// The same from a list built in pieces (shared columns of several studies' tables).
  void add(const NamedValues& values);
};

/// A nullable real: NULL for NaN (SQLite's own rule, made explicit).
StoreValue real_or_null(double v);

/// One writer per results folder: an exclusive lock (flock) on DIR/.peglab.lock, held for
/// the life of this object and released by the kernel whatever ends the process. A second
/// suite on the same folder gets an InputError at once naming the holder's pid.
class FolderLock {
 public:
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

class ResultStore {
 public:
  /// Opens (creating if needed) path with its meta and runs tables.
  explicit ResultStore(const std::string& path);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Before resuming from an existing store: InputError if it is damaged (empty file,
  /// failed integrity check, not a peglab store), saying what is wrong and how to
  /// recover what it holds. The file is never changed or removed.
  static void check_resumable(const std::string& path);

  /// Creates the tables that do not exist yet and remembers every declaration, against
  /// which commit_run checks rows. InputError if a table of that name already exists with
  /// other columns (a store made by another peglab, or two studies declaring one table
  /// differently).
  void declare(const std::vector<TableSpec>& tables);

  /// Keys of the finished units.
  std::set<std::string> finished() const;
  /// Writes rows and marks key finished, in one transaction (all or nothing). unit_id
  /// (a digest of everything that determines the unit's result), phase (1: needs no
  /// other unit's result, 2: built from phase 1's), seconds (its wall time, wherever it
  /// ran) and expected_cost (the physics steps the scheduler expected) are kept with the
  /// mark; none of them is a result. RunError, nothing written, if a table was not
  /// declared or a row does not match its declaration.
  void commit_run(const std::string& key, const std::string& kind,
                  const std::vector<StoreRows>& rows, const std::string& unit_id = "",
                  int phase = 1, double seconds = std::numeric_limits<double>::quiet_NaN(),
                  double expected_cost = std::numeric_limits<double>::quiet_NaN());
  /// The whole store as bytes (an SQLite database image), for processes that cannot
  /// open the file: MPI workers build their phase-2 units from it.
  std::string snapshot() const;
  /// A read-write in-memory store holding a snapshot's data (never written to a file).
  static std::unique_ptr<ResultStore> from_snapshot(const std::string& bytes);
  /// meta table: what the results were made from (the suite file's text).
  std::string meta(const std::string& key) const;
  void set_meta(const std::string& key, const std::string& value);
  /// Copies every finished unit of the store at path into this one, in one transaction
  /// (peglab merge), creating the tables it has that this one lacks. A unit both stores
  /// hold must have the same rows in both: then it is kept once (merging is idempotent);
  /// if they differ, InputError naming the unit's table and key, and nothing is copied.
  /// Meta is not copied (the caller compares it).
  void merge_from(const std::string& path);
  /// Every meta key and value, by key.
  std::vector<std::pair<std::string, std::string>> all_meta() const;
  /// Runs a query; every column is returned as text ("" for NULL), rows in query order.
  std::vector<std::vector<std::string>> query(const std::string& sql) const;
  /// Writes a query's result as CSV with a header row.
  void export_csv(const std::string& sql, const std::string& path) const;

 private:
  struct InMemory {};
  explicit ResultStore(InMemory);
  void exec(const std::string& sql) const;
  void check_rows(const StoreRows& rows) const;
  void insert_rows(const StoreRows& rows);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab
