#pragma once
// The results store of a suite: one SQLite file in which every finished run is committed
// in one transaction together with its "done" mark, so a crash or Ctrl-C loses at most
// the runs that were still going, and --resume knows exactly what is finished.

#include <limits>
#include <memory>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace peglab {

/// A value for one column: NULL, integer, real or text.
using StoreValue = std::variant<std::monostate, long long, double, std::string>;
using StoreRow = std::vector<StoreValue>;

/// Rows for one table, written together with a run.
struct StoreRows {
  std::string table;
  std::vector<StoreRow> rows;
};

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
  /// Opens (creating if needed) path and its schema.
  explicit ResultStore(const std::string& path);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Before resuming from an existing store: InputError if it is damaged (empty file,
  /// failed integrity check, not a peglab store), saying what is wrong and how to
  /// recover what it holds. The file is never changed or removed.
  static void check_resumable(const std::string& path);

  /// Keys of the finished runs.
  std::set<std::string> finished() const;
  /// Writes rows and marks key finished, in one transaction (all or nothing). unit_id
  /// (a digest of everything that determines the run's result), seconds (its wall time,
  /// wherever it ran) and expected_cost (the physics steps the scheduler expected) are
  /// kept with the mark; none of them is a result.
  void commit_run(const std::string& key, const std::string& kind,
                  const std::vector<StoreRows>& rows, const std::string& unit_id = "",
                  double seconds = std::numeric_limits<double>::quiet_NaN(),
                  double expected_cost = std::numeric_limits<double>::quiet_NaN());
  /// The whole store as bytes (an SQLite database image), for processes that cannot
  /// open the file: MPI workers build their phase-2 runs from it.
  std::string snapshot() const;
  /// A read-write in-memory store holding a snapshot's data (never written to a file).
  static std::unique_ptr<ResultStore> from_snapshot(const std::string& bytes);
  /// meta table: what the results were made from (the suite file's text).
  std::string meta(const std::string& key) const;
  void set_meta(const std::string& key, const std::string& value);
  /// Copies every finished run of the store at path into this one, in one transaction
  /// (peglab merge). A run both stores hold must have the same rows in both: then it is
  /// kept once (merging is idempotent); if they differ, InputError naming the run's table
  /// and key, and nothing is copied. Meta is not copied (the caller compares it).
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
  void add_run_identity_columns();
  void exec(const std::string& sql) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab
