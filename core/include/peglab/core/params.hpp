#pragma once
// Named, typed, ranged parameters with defaults and a one-line doc, so that tasks,
// policies and backends can be configured and swept from the command line or a file
// without knowing each other's structs.

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace peglab {

enum class ParamKind { real, integer, boolean };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::real;
  double default_value = 0.0;
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive
  double max = std::numeric_limits<double>::infinity();   ///< inclusive
  std::string doc;                                        ///< one line, with the unit
};

/// Convenience constructors for spec tables.
ParamSpec real_param(std::string name, double default_value, double min, double max,
                     std::string doc);
ParamSpec integer_param(std::string name, int default_value, int min, int max, std::string doc);
ParamSpec bool_param(std::string name, bool default_value, std::string doc);

/// Values for a fixed list of specs. Every value is validated when set: an unknown
/// name, a value of the wrong kind, NaN or a value out of range throws InputError
/// naming the owner, the key and the valid range.
class ParamSet {
 public:
  ParamSet() = default;
  /// owner names who the parameters belong to in messages, e.g. "task 'peg_insertion'".
  ParamSet(std::string owner, std::vector<ParamSpec> specs);

  bool has(std::string_view name) const;
  void set(std::string_view name, double value);
  /// Parses text as the parameter's kind ("true"/"false"/"1"/"0" for booleans).
  void set_from_string(std::string_view name, std::string_view text);

  double real(std::string_view name) const;
  int integer(std::string_view name) const;
  bool boolean(std::string_view name) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const std::string& owner() const { return owner_; }
  /// Value of the i-th spec.
  double value_at(std::size_t i) const { return values_[i]; }
  /// "name (kind, default, [min, max]): doc" lines, for --help and `peglab list`.
  std::string describe() const;
  /// The range of one spec, as "[min, max]".
  static std::string range_text(const ParamSpec& spec);

 private:
  std::size_t index_of(std::string_view name) const;  // throws InputError if unknown
  std::string owner_;
  std::vector<ParamSpec> specs_;
  std::vector<double> values_;
};

}  // namespace peglab
