#include "peglab/core/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "peglab/core/errors.hpp"

namespace peglab {
namespace {

const char* kind_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::real:
      return "real";
    case ParamKind::integer:
      return "integer";
    case ParamKind::boolean:
      return "boolean";
    case ParamKind::text:
      return "text";
    case ParamKind::reals:
      return "reals";
    case ParamKind::texts:
      return "texts";
  }
  return "?";
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  // fmt, not a literal + string: GCC 12 warns (-Wrestrict) on that
  for (const std::string& w : words) out += fmt::format("{}{}", out.empty() ? "" : ", ", w);
  return out;
}

std::string number_text(double v, ParamKind kind) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (kind == ParamKind::boolean) return v != 0.0 ? "true" : "false";
  return kind == ParamKind::integer ? fmt::format("{}", static_cast<long long>(v))
                                    : fmt::format("{}", v);
}

std::string list_text(const std::vector<double>& values) {
  std::string out;
  for (double v : values) out += fmt::format("{}{}", out.empty() ? "" : ", ", v);
  return fmt::format("[{}]", out);
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// "[a, b]" or "a,b" -> its items, each trimmed and unquoted; "[]" -> none
std::vector<std::string> list_items(std::string_view text) {
  text = trimmed(text);
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    text = trimmed(text.substr(1, text.size() - 2));
  }
  std::vector<std::string> items;
  if (text.empty()) return items;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    std::string_view item = trimmed(text.substr(start, comma - start));
    if (item.size() >= 2 && (item.front() == '"' || item.front() == '\'') &&
        item.back() == item.front()) {
      item = item.substr(1, item.size() - 2);
    }
    items.emplace_back(item);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return items;
}

bool parse_double(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last && !text.empty();
}

}  // namespace

ParamSpec real_param(std::string name, double default_value, double min, double max,
                     std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::real;
  s.default_value = default_value;
  s.min = min;
  s.max = max;
  s.doc = std::move(doc);
  return s;
}

ParamSpec integer_param(std::string name, int default_value, int min, int max, std::string doc) {
  ParamSpec s = real_param(std::move(name), default_value, min, max, std::move(doc));
  s.kind = ParamKind::integer;
  return s;
}

ParamSpec bool_param(std::string name, bool default_value, std::string doc) {
  ParamSpec s = real_param(std::move(name), default_value ? 1.0 : 0.0, 0.0, 1.0, std::move(doc));
  s.kind = ParamKind::boolean;
  return s;
}

ParamSpec text_param(std::string name, std::string default_text, std::vector<std::string> choices,
                     std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::text;
  s.default_text = std::move(default_text);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}

ParamSpec reals_param(std::string name, std::vector<double> default_reals, double min, double max,
                      std::size_t min_count, std::size_t max_count, std::string doc) {
  ParamSpec s = real_param(std::move(name), 0.0, min, max, std::move(doc));
  s.kind = ParamKind::reals;
  s.default_reals = std::move(default_reals);
  s.min_count = min_count;
  s.max_count = max_count;
  return s;
}

ParamSpec texts_param(std::string name, std::vector<std::string> default_texts,
                      std::vector<std::string> choices, std::size_t min_count,
                      std::size_t max_count, std::string doc) {
  ParamSpec s = text_param(std::move(name), "", std::move(choices), std::move(doc));
  s.kind = ParamKind::texts;
  s.default_texts = std::move(default_texts);
  s.min_count = min_count;
  s.max_count = max_count;
  return s;
}

bool is_number(ParamKind kind) {
  return kind == ParamKind::real || kind == ParamKind::integer || kind == ParamKind::boolean;
}

ParamSet::ParamSet(std::string owner, std::vector<ParamSpec> specs)
    : owner_(std::move(owner)), specs_(std::move(specs)) {
  values_.reserve(specs_.size());
  for (const ParamSpec& s : specs_) {
    values_.push_back(Value{s.default_value, s.default_text, s.default_reals, s.default_texts});
  }
}

bool ParamSet::has(std::string_view name) const {
  return std::any_of(specs_.begin(), specs_.end(),
                     [&](const ParamSpec& s) { return s.name == name; });
}

std::size_t ParamSet::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return i;
  }
  std::vector<std::string> known;
  for (const ParamSpec& s : specs_) known.push_back(s.name);
  throw InputError(fmt::format("unknown parameter '{}' for {}; known: {}", name, owner_,
                               known.empty() ? "(none)" : join_words(known)));
}

// The index of name, which the caller reads or writes as `kind` (a number kind stands for
// all three): a mismatch is the caller's mistake, not the user's
std::size_t ParamSet::index_of(std::string_view name, bool list, ParamKind kind) const {
  const std::size_t i = index_of(name);
  const ParamKind have = specs_[i].kind;
  const bool same = list ? have == kind : (is_number(kind) ? is_number(have) : have == kind);
  if (!same) {
    throw RunError(fmt::format("parameter '{}' of {} is a {} parameter, not {}", name, owner_,
                               kind_name(have), kind_name(kind)));
  }
  return i;
}

const ParamSpec& ParamSet::spec(std::string_view name) const { return specs_[index_of(name)]; }

std::string ParamSet::range_text(const ParamSpec& spec) {
  const std::string count = spec.max_count >= 1000
                                ? fmt::format("{}+", spec.min_count)
                                : fmt::format("{}..{}", spec.min_count, spec.max_count);
  switch (spec.kind) {
    case ParamKind::boolean:
      return "true or false";
    case ParamKind::text:
      return spec.choices.empty() ? "a word" : join_words(spec.choices);
    case ParamKind::texts:
      return fmt::format("{} of {}", count,
                         spec.choices.empty() ? "any words" : join_words(spec.choices));
    case ParamKind::reals:
      return fmt::format("{} in [{}, {}]", count, number_text(spec.min, ParamKind::real),
                         number_text(spec.max, ParamKind::real));
    default:
      return fmt::format("[{}, {}]", number_text(spec.min, spec.kind),
                         number_text(spec.max, spec.kind));
  }
}

void ParamSet::check_number(const ParamSpec& spec, double value) const {
  if (!std::isfinite(value)) {
    throw InputError(fmt::format("parameter '{}' of {} must be a finite number, got {}", spec.name,
                                 owner_, value));
  }
  const bool whole = spec.kind == ParamKind::integer || spec.kind == ParamKind::boolean;
  if (whole && value != std::floor(value)) {
    throw InputError(fmt::format("parameter '{}' of {} must be {}, got {}", spec.name, owner_,
                                 spec.kind == ParamKind::integer ? "an integer" : "true or false",
                                 value));
  }
  if (value < spec.min || value > spec.max) {
    const ParamKind shown = spec.kind == ParamKind::reals ? ParamKind::real : spec.kind;
    throw InputError(fmt::format("parameter '{}' of {} = {} is out of range [{}, {}]", spec.name,
                                 owner_, value, number_text(spec.min, shown),
                                 number_text(spec.max, shown)));
  }
}

void ParamSet::check_word(const ParamSpec& spec, const std::string& word) const {
  if (word.empty()) {
    throw InputError(fmt::format("parameter '{}' of {}: an empty word", spec.name, owner_));
  }
  if (!spec.choices.empty() &&
      std::find(spec.choices.begin(), spec.choices.end(), word) == spec.choices.end()) {
    throw InputError(fmt::format("parameter '{}' of {}: unknown value '{}'; known: {}", spec.name,
                                 owner_, word, join_words(spec.choices)));
  }
}

void ParamSet::check_count(const ParamSpec& spec, std::size_t count) const {
  if (count < spec.min_count || count > spec.max_count) {
    throw InputError(fmt::format("parameter '{}' of {} holds {} values; it takes {}", spec.name,
                                 owner_, count, range_text(spec)));
  }
}

void ParamSet::set(std::string_view name, double value) {
  const std::size_t i = index_of(name, false, ParamKind::real);
  check_number(specs_[i], value);
  values_[i].number = value;
  values_[i].set = true;
}

void ParamSet::set_text(std::string_view name, std::string value) {
  const std::size_t i = index_of(name, false, ParamKind::text);
  check_word(specs_[i], value);
  values_[i].word = std::move(value);
  values_[i].set = true;
}

void ParamSet::set_reals(std::string_view name, std::vector<double> values) {
  const std::size_t i = index_of(name, true, ParamKind::reals);
  check_count(specs_[i], values.size());
  for (double v : values) check_number(specs_[i], v);
  values_[i].numbers = std::move(values);
  values_[i].set = true;
}

void ParamSet::set_texts(std::string_view name, std::vector<std::string> values) {
  const std::size_t i = index_of(name, true, ParamKind::texts);
  check_count(specs_[i], values.size());
  for (const std::string& w : values) check_word(specs_[i], w);
  values_[i].words = std::move(values);
  values_[i].set = true;
}

void ParamSet::set_from_string(std::string_view name, std::string_view text) {
  const ParamSpec& spec = specs_[index_of(name)];
  const auto number = [&](std::string_view item) {
    double value = 0.0;
    if (!parse_double(item, value)) {
      throw InputError(fmt::format("parameter '{}' of {} must be {}, got '{}'", name, owner_,
                                   spec.kind == ParamKind::reals ? "a list of numbers" : "a number",
                                   text));
    }
    return value;
  };
  switch (spec.kind) {
    case ParamKind::boolean:
      if (text == "true" || text == "1") return set(name, 1.0);
      if (text == "false" || text == "0") return set(name, 0.0);
      throw InputError(
          fmt::format("parameter '{}' of {} must be true or false, got '{}'", name, owner_, text));
    case ParamKind::text: {
      const std::vector<std::string> words = list_items(text);  // unquoted, trimmed
      return set_text(name, words.size() == 1 ? words.front() : std::string(text));
    }
    case ParamKind::reals: {
      std::vector<double> values;
      for (const std::string& item : list_items(text)) values.push_back(number(item));
      return set_reals(name, std::move(values));
    }
    case ParamKind::texts:
      return set_texts(name, list_items(text));
    default:
      return set(name, number(text));
  }
}

bool ParamSet::is_set(std::string_view name) const { return values_[index_of(name)].set; }

double ParamSet::real(std::string_view name) const {
  return values_[index_of(name, false, ParamKind::real)].number;
}
int ParamSet::integer(std::string_view name) const {
  return static_cast<int>(values_[index_of(name, false, ParamKind::real)].number);
}
bool ParamSet::boolean(std::string_view name) const {
  return values_[index_of(name, false, ParamKind::real)].number != 0.0;
}
const std::string& ParamSet::text(std::string_view name) const {
  return values_[index_of(name, false, ParamKind::text)].word;
}
const std::vector<double>& ParamSet::reals(std::string_view name) const {
  return values_[index_of(name, true, ParamKind::reals)].numbers;
}
const std::vector<std::string>& ParamSet::texts(std::string_view name) const {
  return values_[index_of(name, true, ParamKind::texts)].words;
}

std::string ParamSet::value_text(std::string_view name) const {
  const std::size_t i = index_of(name);
  const Value& v = values_[i];
  switch (specs_[i].kind) {
    case ParamKind::text:
      return v.word;
    case ParamKind::reals:
      return list_text(v.numbers);
    case ParamKind::texts:
      return fmt::format("[{}]", join_words(v.words));
    default:
      return number_text(v.number, specs_[i].kind);
  }
}

std::string ParamSet::describe() const {
  std::string out;
  for (const ParamSpec& s : specs_) {
    ParamSet defaults(owner_, {s});
    std::string def = defaults.value_text(s.name);
    if (def.empty() || def == "[]") def = "(none)";
    out += fmt::format("  {:<24} {:<8} default {:<10} range {:<16} {}\n", s.name, kind_name(s.kind),
                       def, range_text(s), s.doc);
  }
  return out;
}

}  // namespace peglab
