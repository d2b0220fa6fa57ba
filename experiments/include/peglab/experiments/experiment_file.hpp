#pragma once
// Experiment files (TOML). Every key is checked: an unknown key, a value of the wrong
// type or out of range is an InputError whose message starts "<file>:<line>: " and
// names the key, before anything runs.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "peglab/core/params.hpp"

namespace peglab {

class ExperimentFile {
 public:
  /// Parses path; a syntax error is an InputError with the file and line; a directory
  /// and an empty file (no keys, no tables) are refused.
  static ExperimentFile load(const std::string& path);
  /// Parses text as if it were the file called path (for tests); empty text is refused.
  static ExperimentFile parse(const std::string& text, const std::string& path);

  ExperimentFile(ExperimentFile&&) noexcept;
  ExperimentFile& operator=(ExperimentFile&&) noexcept;
  ~ExperimentFile();

  const std::string& path() const { return path_; }

  /// The file's content as TOML rewritten from what was parsed (with any set() applied):
  /// comments, spacing and number spelling do not change it, a value does. What a suite
  /// store keeps of each input, so that --resume notices a changed one.
  std::string canonical() const;

  /// A command-line override "table.key=value" (dotted tables: "learner.pi2.h=5"), set
  /// as if the file said it. The value is read as TOML ("5", "1e-6", "true", "[1, 2]",
  /// "\"bullet\""); anything else is taken as a string, so "experiment.backend=bullet"
  /// works unquoted. Errors about an overridden key or a table the override created name
  /// "--set <assignment>" instead of a file line. InputError on "key" without "=" or a
  /// path through a value that is not a table.
  /// `origin` replaces "--set <assignment>" in those messages (e.g. a suite file's line).
  void set(const std::string& assignment, const std::string& origin = "");

  /// Whether a table (dotted names for nested tables: "learner.pi2") is present.
  bool has_table(const std::string& table) const;
  /// Whether table has a key (not a sub-table) of that name.
  bool has_key(const std::string& table, const std::string& key) const;
  /// Names of the sub-tables of a table ("" for the top level), in file order.
  std::vector<std::string> subtables(const std::string& table) const;
  /// Fails on any key of the table (not a sub-table) that is not in allowed.
  void require_keys_in(const std::string& table, const std::vector<std::string>& allowed) const;
  /// Fails on any sub-table of table (a [table.x] header or an inline table): for tables
  /// that hold only keys, so that a misplaced [task.extra] is not silently ignored.
  void require_leaf(const std::string& table) const;
  /// Fails on any sub-table of table not in allowed.
  void require_subtables_in(const std::string& table,
                            const std::vector<std::string>& allowed) const;

  std::optional<std::string> string(const std::string& table, const std::string& key) const;
  std::optional<std::int64_t> integer(const std::string& table, const std::string& key) const;
  std::optional<bool> boolean(const std::string& table, const std::string& key) const;
  /// A string or a non-empty array of strings (an empty one too with allow_empty).
  std::optional<std::vector<std::string>> strings(const std::string& table, const std::string& key,
                                                  bool allow_empty = false) const;
  /// An integer or an array of integers.
  std::optional<std::vector<std::int64_t>> integers(const std::string& table,
                                                    const std::string& key) const;

  /// A number or an array of numbers (integers are accepted as numbers).
  std::optional<std::vector<double>> reals(const std::string& table, const std::string& key) const;
  /// A non-empty array of arrays of `width` finite numbers each (e.g. points [[a, b], ...]).
  std::optional<std::vector<std::vector<double>>> real_rows(const std::string& table,
                                                            const std::string& key,
                                                            std::size_t width) const;

  /// A non-empty array of non-empty arrays of strings (e.g. DOF sets [["y", "theta"], ...]).
  std::optional<std::vector<std::vector<std::string>>> string_rows(const std::string& table,
                                                                   const std::string& key) const;

  /// Sets every key of table onto params, read as each parameter's kind (a number or
  /// boolean, a string, an array of numbers or of strings); a key params does not know, a
  /// wrong type or a value out of range is an InputError naming the file, line and key.
  /// Sub-tables, and the keys in `elsewhere` (read by the caller), are left alone.
  void apply(const std::string& table, ParamSet& params,
             const std::vector<std::string>& elsewhere = {}) const;

  /// "<file>:<line>: " for a key of a table (or the table itself when key is empty).
  std::string where(const std::string& table, const std::string& key) const;

 private:
  struct Impl;
  ExperimentFile(std::string path, std::unique_ptr<Impl> impl);
  std::string path_;
  std::unique_ptr<Impl> impl_;
  std::string subtable_hint(const std::string& table) const;
  /// dotted names set or created by set(), with the label of the assignment that did it
  std::vector<std::pair<std::string, std::string>> overrides_;
};

}  // namespace peglab
