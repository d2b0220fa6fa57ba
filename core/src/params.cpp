#include "peglab/core/params.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "peglab/core/errors.hpp"

namespace peglab {

ParamSpec real_param(std::string name, double default_value, double min, double max,
                     std::string doc) {
  return {std::move(name), ParamKind::real, default_value, min, max, std::move(doc)};
}
ParamSpec integer_param(std::string name, int default_value, int min, int max, std::string doc) {
  return {std::move(name),          ParamKind::integer,       static_cast<double>(default_value),
          static_cast<double>(min), static_cast<double>(max), std::move(doc)};
}
ParamSpec bool_param(std::string name, bool default_value, std::string doc) {
  return {std::move(name), ParamKind::boolean, default_value ? 1.0 : 0.0, 0.0, 1.0, std::move(doc)};
}

ParamSet::ParamSet(std::string owner, std::vector<ParamSpec> specs)
    : owner_(std::move(owner)), specs_(std::move(specs)) {
  values_.reserve(specs_.size());
  for (const ParamSpec& s : specs_) values_.push_back(s.default_value);
}

bool ParamSet::has(std::string_view name) const {
  for (const ParamSpec& s : specs_) {
    if (s.name == name) return true;
  }
  return false;
}

std::size_t ParamSet::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    if (specs_[i].name == name) return i;
  }
  std::string known;
  for (const ParamSpec& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError(fmt::format("unknown parameter '{}' for {}; known: {}", name, owner_,
                               known.empty() ? "(none)" : known));
}

std::string ParamSet::range_text(const ParamSpec& spec) {
  if (spec.kind == ParamKind::boolean) return "true or false";
  auto bound = [&](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    return spec.kind == ParamKind::integer ? fmt::format("{}", static_cast<long long>(v))
                                           : fmt::format("{}", v);
  };
  return fmt::format("[{}, {}]", bound(spec.min), bound(spec.max));
}

void ParamSet::set(std::string_view name, double value) {
  const std::size_t i = index_of(name);
  const ParamSpec& spec = specs_[i];
  if (!std::isfinite(value)) {
    throw InputError(
        fmt::format("parameter '{}' of {} must be a finite number, got {}", name, owner_, value));
  }
  if (spec.kind != ParamKind::real && value != std::floor(value)) {
    throw InputError(fmt::format("parameter '{}' of {} must be {}, got {}", name, owner_,
                                 spec.kind == ParamKind::integer ? "an integer" : "true or false",
                                 value));
  }
  if (value < spec.min || value > spec.max) {
    throw InputError(fmt::format("parameter '{}' of {} = {} is out of range {}", name, owner_,
                                 value, range_text(spec)));
  }
  values_[i] = value;
}

void ParamSet::set_from_string(std::string_view name, std::string_view text) {
  const ParamSpec& spec = specs_[index_of(name)];
  if (spec.kind == ParamKind::boolean) {
    if (text == "true" || text == "1") return set(name, 1.0);
    if (text == "false" || text == "0") return set(name, 0.0);
    throw InputError(
        fmt::format("parameter '{}' of {} must be true or false, got '{}'", name, owner_, text));
  }
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last) {
    throw InputError(
        fmt::format("parameter '{}' of {} must be a number, got '{}'", name, owner_, text));
  }
  set(name, value);
}

double ParamSet::real(std::string_view name) const { return values_[index_of(name)]; }
int ParamSet::integer(std::string_view name) const {
  return static_cast<int>(values_[index_of(name)]);
}
bool ParamSet::boolean(std::string_view name) const { return values_[index_of(name)] != 0.0; }

std::string ParamSet::describe() const {
  std::string out;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParamSpec& s = specs_[i];
    const char* kind = s.kind == ParamKind::real      ? "real"
                       : s.kind == ParamKind::integer ? "integer"
                                                      : "boolean";
    std::string def = s.kind == ParamKind::boolean ? (s.default_value != 0 ? "true" : "false")
                                                   : fmt::format("{}", s.default_value);
    out += fmt::format("  {:<24} {:<8} default {:<10} range {:<16} {}\n", s.name, kind, def,
                       range_text(s), s.doc);
  }
  return out;
}

}  // namespace peglab
