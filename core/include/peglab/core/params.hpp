#pragma once
// Named, typed, ranged parameters with defaults and a one-line doc, so that tasks,
// policies, backends and suite studies can be configured and swept from the command line
// or a file without knowing each other's structs.
//
// Kinds: numbers (real, integer, boolean), a word (text, optionally from a list of
// choices) and lists (reals: numbers each in [min, max]; texts: words, each from the
// choices when there are any), with a bound on the list's length.

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace peglab {

enum class ParamKind { real, integer, boolean, text, reals, texts };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::real;
  double default_value = 0.0;                             ///< real, integer, boolean
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive; each number of a list
  double max = std::numeric_limits<double>::infinity();   ///< inclusive
  std::string doc;                                        ///< one line, with the unit
  std::string default_text;                               ///< text
  std::vector<double> default_reals;                      ///< reals
  std::vector<std::string> default_texts;                 ///< texts
  std::vector<std::string> choices;  ///< text, texts: the allowed words; empty: any word
  std::size_t min_count = 0;         ///< reals, texts: the list's length
  std::size_t max_count = 1000;
};

/// Convenience constructors for spec tables.
ParamSpec real_param(std::string name, double default_value, double min, double max,
                     std::string doc);
ParamSpec integer_param(std::string name, int default_value, int min, int max, std::string doc);
ParamSpec bool_param(std::string name, bool default_value, std::string doc);
ParamSpec text_param(std::string name, std::string default_text, std::vector<std::string> choices,
                     std::string doc);
ParamSpec reals_param(std::string name, std::vector<double> default_reals, double min, double max,
                      std::size_t min_count, std::size_t max_count, std::string doc);
ParamSpec texts_param(std::string name, std::vector<std::string> default_texts,
                      std::vector<std::string> choices, std::size_t min_count,
                      std::size_t max_count, std::string doc);

/// Whether a kind holds one number (real, integer, boolean).
bool is_number(ParamKind kind);

/// Values for a fixed list of specs. Every value is validated when set: an unknown
/// name, a value of the wrong kind, NaN, a value out of range, a word not among the
/// choices or a list of the wrong length throws InputError naming the owner, the key and
/// what is allowed.
class ParamSet {
 public:
  ParamSet() = default;
  /// owner names who the parameters belong to in messages, e.g. "task 'peg_insertion'".
  ParamSet(std::string owner, std::vector<ParamSpec> specs);

  bool has(std::string_view name) const;
  /// The spec called name (InputError listing the known names if there is none).
  const ParamSpec& spec(std::string_view name) const;
  /// A number (real, integer or boolean parameters).
  void set(std::string_view name, double value);
  void set_text(std::string_view name, std::string value);
  void set_reals(std::string_view name, std::vector<double> values);
  void set_texts(std::string_view name, std::vector<std::string> values);
  /// Parses text as the parameter's kind: "true"/"false"/"1"/"0" for booleans, a number,
  /// a word, or a list written "[a, b]" or "a,b" (quotes around words are optional).
  void set_from_string(std::string_view name, std::string_view text);
  /// Whether the value was set (by any setter) rather than left at its default.
  bool is_set(std::string_view name) const;

  double real(std::string_view name) const;
  int integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& text(std::string_view name) const;
  const std::vector<double>& reals(std::string_view name) const;
  const std::vector<std::string>& texts(std::string_view name) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const std::string& owner() const { return owner_; }
  /// "name (kind, default, [min, max]): doc" lines, for --help and `peglab list`.
  std::string describe() const;
  /// The range of one spec, as "[min, max]", its choices, or the list's bounds.
  static std::string range_text(const ParamSpec& spec);
  /// The value of one parameter as text ("0.5", "true", "box2d", "[1, 2]").
  std::string value_text(std::string_view name) const;

 private:
  struct Value {
    double number = 0.0;
    std::string word;
    std::vector<double> numbers;
    std::vector<std::string> words;
    bool set = false;
  };
  std::size_t index_of(std::string_view name) const;  // throws InputError if unknown
  std::size_t index_of(std::string_view name, bool list, ParamKind kind) const;
  void check_number(const ParamSpec& spec, double value) const;
  void check_word(const ParamSpec& spec, const std::string& word) const;
  void check_count(const ParamSpec& spec, std::size_t count) const;
  std::string owner_;
  std::vector<ParamSpec> specs_;
  std::vector<Value> values_;
};

}  // namespace peglab
