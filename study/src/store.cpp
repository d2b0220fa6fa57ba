#include "peglab/study/store.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <sqlite3.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>

#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

// The store's own tables: what the results were made from, and the finished units
constexpr const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS runs(key TEXT PRIMARY KEY, kind TEXT, finished_at TEXT, unit_id TEXT,
  phase INTEGER, seconds REAL, expected_cost REAL);
)";

const char* sql_type(ColumnType type) {
  switch (type) {
    case ColumnType::integer:
      return "INTEGER";
    case ColumnType::real:
      return "REAL";
    case ColumnType::text:
      return "TEXT";
  }
  return "";
}

// whether a value may go into a column of that type (NULL into any)
bool fits(const StoreValue& v, ColumnType type) {
  if (std::holds_alternative<std::monostate>(v)) return true;
  switch (type) {
    case ColumnType::integer:
      return std::holds_alternative<long long>(v);
    case ColumnType::real:
      return std::holds_alternative<double>(v);
    case ColumnType::text:
      return std::holds_alternative<std::string>(v);
  }
  return false;
}

std::string format_text(sqlite3_stmt* stmt, int column) {
  switch (sqlite3_column_type(stmt, column)) {
    case SQLITE_NULL:
      return "";
    case SQLITE_INTEGER:
      return fmt::format("{}", sqlite3_column_int64(stmt, column));
    case SQLITE_FLOAT:
      return fmt::format("{}", sqlite3_column_double(stmt, column));  // round-trip
    default:
      return reinterpret_cast<const char*>(sqlite3_column_text(stmt, column));
  }
}

}  // namespace

FolderLock::FolderLock(const std::string& folder) {
  const std::string path = folder + "/.peglab.lock";
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw InputError("cannot lock the results folder '" + folder + "': " + std::strerror(errno));
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[128] = {};
    const ssize_t n = pread(fd_, holder, sizeof holder - 1, 0);
    std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "another process";
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    close(fd_);
    fd_ = -1;
    throw InputError("the results folder '" + folder + "' is in use by another peglab (" + who +
                     "): one writer per folder; wait for it, or use another --out");
  }
  const std::string me = fmt::format("pid {} since {:%Y-%m-%d %H:%M:%S} UTC\n",
                                     static_cast<long>(getpid()), fmt::gmtime(std::time(nullptr)));
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the lock holds without the note; only the message to a second writer is poorer
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

std::string TableSpec::create_sql() const {
  std::string sql = "CREATE TABLE IF NOT EXISTS " + name + "(";
  for (const Column& c : columns) sql += fmt::format("{} {}, ", c.name, sql_type(c.type));
  std::string pk;
  for (const std::string& k : key) pk += (pk.empty() ? "" : ", ") + k;
  return sql + "PRIMARY KEY(" + pk + "))";
}

const Column* TableSpec::column(const std::string& column_name) const {
  for (const Column& c : columns) {
    if (c.name == column_name) return &c;
  }
  return nullptr;
}

void StoreRows::add(std::initializer_list<std::pair<const char*, StoreValue>> values) {
  NamedValues named;
  named.reserve(values.size());
  for (const auto& [name, value] : values) named.emplace_back(name, value);
  add(named);
}

void StoreRows::add(const NamedValues& values) {
  StoreRow row;
  row.reserve(values.size());
  const bool first = rows.empty();
  std::size_t i = 0;
  for (const auto& [name, value] : values) {
    if (first) {
      columns.emplace_back(name);
    } else if (i >= columns.size() || columns[i] != name) {
      throw RunError(fmt::format("table {}: a row names column '{}' where the first named '{}'",
                                 table, name, i < columns.size() ? columns[i] : "(none)"));
    }
    row.push_back(value);
    ++i;
  }
  if (!first && i != columns.size()) {
    throw RunError(
        fmt::format("table {}: a row of {} values, the first had {}", table, i, columns.size()));
  }
  rows.push_back(std::move(row));
}

StoreValue real_or_null(double v) { return std::isnan(v) ? StoreValue{} : StoreValue{v}; }

struct ResultStore::Impl {
  sqlite3* db = nullptr;
  std::string path;
  std::map<std::string, TableSpec> tables;  // declared
};

ResultStore::ResultStore(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (sqlite3_open(path.c_str(), &impl_->db) != SQLITE_OK) {
    const std::string message = impl_->db ? sqlite3_errmsg(impl_->db) : "out of memory";
    sqlite3_close(impl_->db);
    impl_->db = nullptr;
    throw RunError("cannot open the results store '" + path + "': " + message);
  }
  sqlite3_busy_timeout(impl_->db, 5000);
  // durable commits: a run marked finished survives a crash or a power cut
  exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
  exec(kSchema);
}

ResultStore::ResultStore(InMemory) : impl_(std::make_unique<Impl>()) {
  impl_->path = "(a copy of the coordinator's store)";
  if (sqlite3_open(":memory:", &impl_->db) != SQLITE_OK) {
    throw RunError("cannot open an in-memory results store");
  }
}

void ResultStore::declare(const std::vector<TableSpec>& tables) {
  for (const TableSpec& t : tables) {
    std::vector<std::string> have;
    for (const auto& column : query("PRAGMA table_info(" + t.name + ")")) have.push_back(column[1]);
    std::vector<std::string> want;
    for (const Column& c : t.columns) want.push_back(c.name);
    if (!have.empty() && have != want) {
      throw InputError(
          fmt::format("results store '{}': table {} has other columns than this "
                      "peglab declares for it (made by another version?)",
                      impl_->path, t.name));
    }
    const auto known = impl_->tables.find(t.name);
    if (known != impl_->tables.end() && known->second.create_sql() != t.create_sql()) {
      throw RunError("two studies declare table " + t.name + " differently");
    }
    if (have.empty()) exec(t.create_sql());
    impl_->tables[t.name] = t;
  }
}

std::string ResultStore::snapshot() const {
  sqlite3_int64 size = 0;
  unsigned char* bytes = sqlite3_serialize(impl_->db, "main", &size, 0);
  if (bytes == nullptr) throw RunError("results store '" + impl_->path + "': cannot copy it");
  std::string out(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size));
  sqlite3_free(bytes);
  return out;
}

std::unique_ptr<ResultStore> ResultStore::from_snapshot(const std::string& bytes) {
  std::unique_ptr<ResultStore> store(new ResultStore(InMemory{}));
  auto* copy = static_cast<unsigned char*>(sqlite3_malloc64(bytes.size()));
  if (copy == nullptr) throw RunError("out of memory copying a results store");
  std::memcpy(copy, bytes.data(), bytes.size());
  // bytes 18-19 of the header say "write-ahead log" (2) for the file's store; an
  // in-memory copy has no log, so mark it a rollback-journal database (1)
  if (bytes.size() > 19 && copy[18] == 2) copy[18] = copy[19] = 1;
  if (sqlite3_deserialize(store->impl_->db, "main", copy, static_cast<sqlite3_int64>(bytes.size()),
                          static_cast<sqlite3_int64>(bytes.size()),
                          SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_RESIZEABLE) !=
      SQLITE_OK) {
    throw RunError("cannot read a copy of the results store: " +
                   std::string(sqlite3_errmsg(store->impl_->db)));
  }
  store->query("SELECT count(*) FROM runs");  // fails here, not later, if the copy is bad
  return store;
}

ResultStore::~ResultStore() { sqlite3_close(impl_->db); }

void ResultStore::check_resumable(const std::string& path) {
  const std::string keep = "; it was left as it is. Recover what it holds with `sqlite3 " + path +
                           " .recover > recovered.sql`, or start again with another --out";
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) return;  // nothing there: a fresh store
  const bool empty = std::fgetc(probe) == EOF;
  std::fclose(probe);
  if (empty) {
    throw InputError("results store '" + path +
                     "' is an empty file (0 bytes): its finished runs are lost, and resuming "
                     "would silently redo them all" +
                     keep);
  }
  sqlite3* db = nullptr;
  // read-only, so that checking cannot change the damaged file (the write-ahead log, if
  // any, is still read)
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError("results store '" + path + "' cannot be opened: " + message + keep);
  }
  std::string problem;
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, "PRAGMA quick_check", -1, &stmt, nullptr) != SQLITE_OK) {
    problem = sqlite3_errmsg(db);
  } else {
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
      const std::string line = text ? text : "";
      if (line != "ok") problem += (problem.empty() ? "" : "; ") + line;
      if (problem.size() > 300) break;
    }
    if (problem.empty() && sqlite3_errcode(db) != SQLITE_OK && sqlite3_errcode(db) != SQLITE_DONE) {
      problem = sqlite3_errmsg(db);
    }
  }
  sqlite3_finalize(stmt);
  if (problem.empty() &&
      sqlite3_exec(db, "SELECT key FROM runs LIMIT 1; SELECT key FROM meta LIMIT 1", nullptr,
                   nullptr, nullptr) != SQLITE_OK) {
    problem = std::string("not a peglab results store (") + sqlite3_errmsg(db) + ")";
  }
  sqlite3_close(db);
  if (!problem.empty()) {
    throw InputError("results store '" + path + "' is damaged: " + problem + keep);
  }
}

void ResultStore::exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(impl_->db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw RunError("results store '" + impl_->path + "': " + message);
  }
}

std::set<std::string> ResultStore::finished() const {
  std::set<std::string> keys;
  for (const auto& row : query("SELECT key FROM runs")) keys.insert(row[0]);
  return keys;
}

void ResultStore::check_rows(const StoreRows& t) const {
  const auto it = impl_->tables.find(t.table);
  if (it == impl_->tables.end()) {
    throw RunError("results store: rows for table " + t.table + ", which no study declared");
  }
  if (t.rows.empty()) return;  // a unit with nothing to record
  const TableSpec& spec = it->second;
  std::set<std::string> named(t.columns.begin(), t.columns.end());
  if (named.size() != t.columns.size() || t.columns.size() != spec.columns.size()) {
    throw RunError(
        fmt::format("results store: rows for table {} name {} columns (some twice?); "
                    "it has {}",
                    t.table, t.columns.size(), spec.columns.size()));
  }
  std::vector<ColumnType> types;
  for (const std::string& name : t.columns) {
    const Column* c = spec.column(name);
    if (c == nullptr) throw RunError("results store: table " + t.table + " has no column " + name);
    types.push_back(c->type);
  }
  for (const StoreRow& row : t.rows) {
    if (row.size() != types.size()) {
      throw RunError(
          fmt::format("results store: a row of {} values for table {}", row.size(), t.table));
    }
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (!fits(row[i], types[i])) {
        throw RunError(fmt::format("results store: table {}, column {}: a value of the wrong type",
                                   t.table, t.columns[i]));
      }
    }
  }
}

void ResultStore::insert_rows(const StoreRows& t) {
  std::string names, marks;
  for (const std::string& c : t.columns) {
    names += (names.empty() ? "" : ", ") + c;
    marks += marks.empty() ? "?" : ",?";
  }
  const std::string sql = "INSERT INTO " + t.table + "(" + names + ") VALUES(" + marks + ")";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(impl_->db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    throw RunError("results store: " + std::string(sqlite3_errmsg(impl_->db)));
  }
  for (const StoreRow& row : t.rows) {
    sqlite3_reset(stmt);
    for (std::size_t i = 0; i < row.size(); ++i) {
      const int c = static_cast<int>(i) + 1;
      if (const auto* v = std::get_if<long long>(&row[i])) {
        sqlite3_bind_int64(stmt, c, *v);
      } else if (const auto* d = std::get_if<double>(&row[i])) {
        sqlite3_bind_double(stmt, c, *d);  // NaN is stored as NULL by SQLite
      } else if (const auto* s = std::get_if<std::string>(&row[i])) {
        sqlite3_bind_text(stmt, c, s->c_str(), -1, SQLITE_TRANSIENT);
      } else {
        sqlite3_bind_null(stmt, c);
      }
    }
    if (sqlite3_step(stmt) != SQLITE_DONE) {
      const std::string message = sqlite3_errmsg(impl_->db);
      sqlite3_finalize(stmt);
      throw RunError("results store: table " + t.table + ": " + message);
    }
  }
  sqlite3_finalize(stmt);
}

void ResultStore::commit_run(const std::string& key, const std::string& kind,
                             const std::vector<StoreRows>& tables, const std::string& unit_id,
                             int phase, double seconds, double expected_cost) {
  for (const StoreRows& t : tables) check_rows(t);  // before anything is written
  exec("BEGIN IMMEDIATE");
  try {
    for (const StoreRows& t : tables) {
      if (!t.rows.empty()) insert_rows(t);
    }
    sqlite3_stmt* mark = nullptr;
    sqlite3_prepare_v2(impl_->db, "INSERT INTO runs VALUES(?, ?, datetime('now'), ?, ?, ?, ?)", -1,
                       &mark, nullptr);
    sqlite3_bind_text(mark, 1, key.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(mark, 2, kind.c_str(), -1, SQLITE_TRANSIENT);
    if (unit_id.empty()) {
      sqlite3_bind_null(mark, 3);
    } else {
      sqlite3_bind_text(mark, 3, unit_id.c_str(), -1, SQLITE_TRANSIENT);
    }
    sqlite3_bind_int(mark, 4, phase);
    for (const auto& [column, value] : {std::pair{5, seconds}, std::pair{6, expected_cost}}) {
      if (std::isfinite(value)) {
        sqlite3_bind_double(mark, column, value);
      } else {
        sqlite3_bind_null(mark, column);
      }
    }
    const int rc = sqlite3_step(mark);
    sqlite3_finalize(mark);
    if (rc != SQLITE_DONE)
      throw RunError("results store: " + std::string(sqlite3_errmsg(impl_->db)));
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<std::pair<std::string, std::string>> ResultStore::all_meta() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& row : query("SELECT key, value FROM meta ORDER BY key")) {
    out.emplace_back(row[0], row[1]);
  }
  return out;
}

void ResultStore::merge_from(const std::string& path) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(impl_->db, "ATTACH DATABASE ? AS shard", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, path.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    throw InputError("cannot open the results store '" + path + "': " + sqlite3_errmsg(impl_->db));
  }
  try {
    exec("BEGIN IMMEDIATE");
    // the shard's tables this store lacks, as the shard created them (the suite that finishes
    // the merge declares them again and checks their columns)
    for (const auto& row : query("SELECT s.sql FROM shard.sqlite_master s WHERE s.type = 'table' "
                                 "AND s.name NOT IN (SELECT name FROM main.sqlite_master)")) {
      exec(row[0]);
    }
    // the result tables with their primary-key columns, from the schema itself
    std::vector<std::pair<std::string, std::vector<std::string>>> tables;
    for (const auto& row : query("SELECT name FROM main.sqlite_master WHERE type = 'table' AND "
                                 "name != 'meta' AND name IN (SELECT name FROM "
                                 "shard.sqlite_master) ORDER BY name")) {
      std::vector<std::pair<int, std::string>> pk;
      for (const auto& column : query("PRAGMA main.table_info(" + row[0] + ")")) {
        if (std::stoi(column[5]) > 0) pk.emplace_back(std::stoi(column[5]), column[1]);
      }
      std::sort(pk.begin(), pk.end());
      std::vector<std::string> names;
      for (const auto& [order, name] : pk) names.push_back(name);
      tables.emplace_back(row[0], names);
    }
    for (const auto& [table, pk] : tables) {
      // every peglab table has a key; runs' finished_at differs between two stores that
      // both finished a run, and is not a result
      if (pk.empty() || table == "runs") continue;
      // a shard row unlike this store's row of the same key: two results for one run
      std::string same_key;
      for (const std::string& c : pk) {
        same_key += (same_key.empty() ? "" : " AND ") + ("m." + c + " = d." + c);
      }
      std::string key_columns;
      for (const std::string& c : pk) key_columns += (key_columns.empty() ? "d." : ", d.") + c;
      const auto conflicts = query(fmt::format(
          "SELECT {} FROM (SELECT * FROM shard.{} EXCEPT SELECT * FROM main.{}) AS d WHERE "
          "EXISTS (SELECT 1 FROM main.{} AS m WHERE {}) LIMIT 1",
          key_columns, table, table, table, same_key));
      if (!conflicts.empty()) {
        std::string key;
        for (const std::string& v : conflicts.front()) key += (key.empty() ? "" : ", ") + v;
        throw InputError(fmt::format(
            "'{}' and the stores merged before it hold two different results for one run: "
            "table {}, key ({}); they were not made from the same inputs and binary",
            path, table, key));
      }
      exec(fmt::format("INSERT OR IGNORE INTO main.{} SELECT * FROM shard.{}", table, table));
    }
    // one unit id (a digest of what determines the run's result) for one run key
    const auto other_id = query(
        "SELECT d.key FROM shard.runs AS d JOIN main.runs AS m ON m.key = d.key WHERE "
        "d.unit_id IS NOT NULL AND m.unit_id IS NOT NULL AND d.unit_id != m.unit_id LIMIT 1");
    if (!other_id.empty()) {
      throw InputError(fmt::format(
          "'{}' and the stores merged before it hold run '{}' under two different unit ids: "
          "they were made from different inputs",
          path, other_id.front().front()));
    }
    // the finished marks, kept as the first store wrote them
    exec(
        "INSERT OR IGNORE INTO main.runs(key, kind, finished_at, unit_id, phase, seconds, "
        "expected_cost) SELECT key, kind, finished_at, unit_id, phase, seconds, expected_cost "
        "FROM shard.runs");
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_exec(impl_->db, "DETACH DATABASE shard", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE shard");
}

std::string ResultStore::meta(const std::string& key) const {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(impl_->db, "SELECT value FROM meta WHERE key = ?", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  std::string value;
  if (sqlite3_step(stmt) == SQLITE_ROW) value = format_text(stmt, 0);
  sqlite3_finalize(stmt);
  return value;
}

void ResultStore::set_meta(const std::string& key, const std::string& value) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(impl_->db, "INSERT OR REPLACE INTO meta VALUES(?, ?)", -1, &stmt, nullptr);
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) throw RunError("results store: " + std::string(sqlite3_errmsg(impl_->db)));
}

std::vector<std::vector<std::string>> ResultStore::query(const std::string& sql) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(impl_->db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    throw RunError("results store: " + std::string(sqlite3_errmsg(impl_->db)) + " in " + sql);
  }
  std::vector<std::vector<std::string>> rows;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(stmt); ++c) row.push_back(format_text(stmt, c));
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(stmt);
  return rows;
}

void ResultStore::export_csv(const std::string& sql, const std::string& path) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(impl_->db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    throw RunError("results store: " + std::string(sqlite3_errmsg(impl_->db)) + " in " + sql);
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    sqlite3_finalize(stmt);
    throw RunError("cannot write '" + path + "'");
  }
  const int columns = sqlite3_column_count(stmt);
  for (int c = 0; c < columns; ++c)
    fmt::print(f, "{}{}", c ? "," : "", sqlite3_column_name(stmt, c));
  fmt::print(f, "\n");
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    for (int c = 0; c < columns; ++c) fmt::print(f, "{}{}", c ? "," : "", format_text(stmt, c));
    fmt::print(f, "\n");
  }
  sqlite3_finalize(stmt);
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path + "'");
}

}  // namespace peglab
