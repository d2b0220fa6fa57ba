#pragma once
// The results store of a suite: one SQLite file in which every finished run is committed
// in one transaction together with its "done" mark, so a crash or Ctrl-C loses at most
// the runs that were still going, and --resume knows exactly what is finished.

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
  /// Writes rows and marks key finished, in one transaction (all or nothing).
  void commit_run(const std::string& key, const std::string& kind,
                  const std::vector<StoreRows>& rows);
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
  void exec(const std::string& sql) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peglab
