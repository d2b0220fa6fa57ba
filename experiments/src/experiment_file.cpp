#include "peglab/experiments/experiment_file.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "peglab/core/errors.hpp"

namespace peglab {

struct ExperimentFile::Impl {
  toml::table root;
};

ExperimentFile::ExperimentFile(std::string path, std::unique_ptr<Impl> impl)
    : path_(std::move(path)), impl_(std::move(impl)) {}
ExperimentFile::ExperimentFile(ExperimentFile&&) noexcept = default;
ExperimentFile& ExperimentFile::operator=(ExperimentFile&&) noexcept = default;
ExperimentFile::~ExperimentFile() = default;

ExperimentFile ExperimentFile::load(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a directory, not an experiment file");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the experiment file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

ExperimentFile ExperimentFile::parse(const std::string& text, const std::string& path) {
  auto impl = std::make_unique<Impl>();
  try {
    impl->root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  // an empty file would run every default: almost certainly the wrong file
  if (impl->root.empty()) throw InputError(path + ": the file is empty (no tables, no keys)");
  return ExperimentFile(path, std::move(impl));
}

std::string ExperimentFile::canonical() const {
  std::ostringstream out;
  out << toml::toml_formatter(impl_->root, toml::format_flags::none);
  return out.str();
}

namespace {

const toml::table* find_table(const toml::table& root, const std::string& dotted) {
  if (dotted.empty()) return &root;
  const toml::table* t = &root;
  std::size_t start = 0;
  while (t != nullptr) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot - start);
    t = t->get_as<toml::table>(part);
    if (dot == std::string::npos) return t;
    start = dot + 1;
  }
  return nullptr;
}

std::string qualified(const std::string& table, const std::string& key) {
  return table.empty() ? key : table + "." + key;
}

}  // namespace

void ExperimentFile::set(const std::string& assignment, const std::string& origin) {
  const std::string label = origin.empty() ? "--set " + assignment : origin;
  const std::size_t eq = assignment.find('=');
  const std::string dotted = assignment.substr(0, eq);
  if (eq == std::string::npos || dotted.empty() || dotted.front() == '.' || dotted.back() == '.' ||
      dotted.find("..") != std::string::npos) {
    throw InputError(label + ": expected table.key=value");
  }
  const std::string text = assignment.substr(eq + 1);
  // the value as TOML, else as a plain string
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + text);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("value", text);
  }
  toml::table* t = &impl_->root;
  std::size_t start = 0;
  for (std::size_t dot = dotted.find('.'); dot != std::string::npos;
       dot = dotted.find('.', start)) {
    const std::string part = dotted.substr(start, dot - start);
    const std::string so_far = dotted.substr(0, dot);
    if (!t->contains(part)) {
      t->insert_or_assign(part, toml::table{});
      overrides_.emplace_back(so_far, label);
    }
    t = t->get_as<toml::table>(part);
    if (t == nullptr) {
      throw InputError(fmt::format("{}: '{}' is a value, not a table", label, so_far));
    }
    start = dot + 1;
  }
  t->insert_or_assign(dotted.substr(start), *parsed.get("value"));
  overrides_.emplace_back(dotted, label);
}

std::string ExperimentFile::where(const std::string& table, const std::string& key) const {
  const std::string name = key.empty() ? table : qualified(table, key);
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    if (it->first == name) return it->second + ": ";
  }
  const toml::table* t = find_table(impl_->root, table);
  std::uint32_t line = 0;
  if (t != nullptr) {
    if (!key.empty()) {
      if (const toml::node* n = t->get(key)) line = n->source().begin.line;
    } else {
      line = t->source().begin.line;
    }
  }
  return line > 0 ? fmt::format("{}:{}: ", path_, line) : path_ + ": ";
}

bool ExperimentFile::has_table(const std::string& table) const {
  return find_table(impl_->root, table) != nullptr;
}

bool ExperimentFile::has_key(const std::string& table, const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  const toml::node* n = t != nullptr ? t->get(key) : nullptr;
  return n != nullptr && !n->is_table();
}

std::vector<std::string> ExperimentFile::subtables(const std::string& table) const {
  std::vector<std::string> names;
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr) return names;
  std::vector<std::pair<std::uint32_t, std::string>> ordered;
  for (const auto& [key, node] : *t) {
    if (node.is_table()) ordered.emplace_back(node.source().begin.line, std::string(key.str()));
  }
  std::sort(ordered.begin(), ordered.end());
  for (auto& [line, name] : ordered) names.push_back(std::move(name));
  return names;
}

void ExperimentFile::require_keys_in(const std::string& table,
                                     const std::vector<std::string>& allowed) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr) return;
  for (const auto& [key, node] : *t) {
    if (node.is_table()) continue;
    const std::string name(key.str());
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      if (allowed.empty()) {
        throw InputError(fmt::format(
            "{}'{}' cannot stand directly in {}: it belongs in one of {}", where(table, name), name,
            table.empty() ? "the file" : "[" + table + "]", subtable_hint(table)));
      }
      std::string known;
      for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw InputError(fmt::format("{}unknown key '{}' in [{}]; known keys: {}", where(table, name),
                                   name, table, known));
    }
  }
}

void ExperimentFile::require_leaf(const std::string& table) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr) return;
  for (const auto& [key, node] : *t) {
    const toml::table* sub = node.as_table();
    if (sub == nullptr) continue;
    const std::string name(key.str());
    if (sub->is_inline()) {
      throw InputError(fmt::format("{}'{}' must be a value, not an inline table",
                                   where(table, name), qualified(table, name)));
    }
    throw InputError(fmt::format("{}unknown table [{}]: [{}] holds keys only",
                                 where(qualified(table, name), ""), qualified(table, name), table));
  }
}

std::string ExperimentFile::subtable_hint(const std::string& table) const {
  if (table.empty()) return "the file's tables, e.g. [experiment]";
  return "[" + table + ".<name>]";
}

void ExperimentFile::require_subtables_in(const std::string& table,
                                          const std::vector<std::string>& allowed) const {
  for (const std::string& name : subtables(table)) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string known;
      for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw InputError(fmt::format("{}unknown table [{}]; known: {}",
                                   where(qualified(table, name), ""), qualified(table, name),
                                   known));
    }
  }
}

std::optional<std::string> ExperimentFile::string(const std::string& table,
                                                  const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  if (auto v = t->get_as<std::string>(key)) return v->get();
  throw InputError(
      fmt::format("{}'{}' must be a string", where(table, key), qualified(table, key)));
}

std::optional<std::int64_t> ExperimentFile::integer(const std::string& table,
                                                    const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  if (auto v = t->get_as<std::int64_t>(key)) return v->get();
  throw InputError(
      fmt::format("{}'{}' must be an integer", where(table, key), qualified(table, key)));
}

std::optional<bool> ExperimentFile::boolean(const std::string& table,
                                            const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  if (auto v = t->get_as<bool>(key)) return v->get();
  throw InputError(
      fmt::format("{}'{}' must be true or false", where(table, key), qualified(table, key)));
}

std::optional<std::vector<std::string>> ExperimentFile::strings(const std::string& table,
                                                                const std::string& key,
                                                                bool allow_empty) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  if (auto v = t->get_as<std::string>(key)) return std::vector<std::string>{v->get()};
  if (auto arr = t->get_as<toml::array>(key)) {
    std::vector<std::string> out;
    for (const toml::node& n : *arr) {
      auto s = n.as_string();
      if (s == nullptr) break;
      out.push_back(s->get());
    }
    if (out.size() == arr->size() && (allow_empty || !out.empty())) return out;
  }
  throw InputError(fmt::format("{}'{}' must be a string or {}array of strings", where(table, key),
                               qualified(table, key), allow_empty ? "an " : "a non-empty "));
}

std::optional<std::vector<std::int64_t>> ExperimentFile::integers(const std::string& table,
                                                                  const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  if (auto v = t->get_as<std::int64_t>(key)) return std::vector<std::int64_t>{v->get()};
  if (auto arr = t->get_as<toml::array>(key)) {
    std::vector<std::int64_t> out;
    for (const toml::node& n : *arr) {
      auto i = n.as_integer();
      if (i == nullptr) break;
      out.push_back(i->get());
    }
    if (out.size() == arr->size() && !out.empty()) return out;
  }
  throw InputError(fmt::format("{}'{}' must be an integer or a non-empty array of integers",
                               where(table, key), qualified(table, key)));
}

std::optional<std::vector<std::vector<double>>> ExperimentFile::real_rows(const std::string& table,
                                                                          const std::string& key,
                                                                          std::size_t width) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  const auto fail = [&] {
    return InputError(fmt::format("{}'{}' must be a non-empty array of [{}] arrays of numbers",
                                  where(table, key), qualified(table, key),
                                  width == 2 ? "a, b" : fmt::format("{} numbers", width)));
  };
  const toml::array* rows = t->get_as<toml::array>(key);
  if (rows == nullptr || rows->empty()) throw fail();
  std::vector<std::vector<double>> out;
  for (const toml::node& row : *rows) {
    const toml::array* values = row.as_array();
    if (values == nullptr || values->size() != width) throw fail();
    std::vector<double> numbers;
    for (const toml::node& n : *values) {
      if (auto f = n.as_floating_point()) {
        numbers.push_back(f->get());
      } else if (auto i = n.as_integer()) {
        numbers.push_back(static_cast<double>(i->get()));
      } else {
        throw fail();
      }
      if (!std::isfinite(numbers.back())) throw fail();
    }
    out.push_back(std::move(numbers));
  }
  return out;
}

std::optional<std::vector<std::vector<std::string>>> ExperimentFile::string_rows(
    const std::string& table, const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  const auto fail = [&] {
    return InputError(fmt::format(
        "{}'{}' must be a non-empty array of non-empty arrays of strings, e.g. [[\"y\", "
        "\"theta\"]]",
        where(table, key), qualified(table, key)));
  };
  const toml::array* rows = t->get_as<toml::array>(key);
  if (rows == nullptr || rows->empty()) throw fail();
  std::vector<std::vector<std::string>> out;
  for (const toml::node& row : *rows) {
    const toml::array* values = row.as_array();
    if (values == nullptr || values->empty()) throw fail();
    std::vector<std::string> names;
    for (const toml::node& n : *values) {
      const auto* s = n.as_string();
      if (s == nullptr) throw fail();
      names.push_back(s->get());
    }
    out.push_back(std::move(names));
  }
  return out;
}

std::optional<std::vector<double>> ExperimentFile::reals(const std::string& table,
                                                         const std::string& key) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr || !t->contains(key)) return std::nullopt;
  // inf and nan are refused like a wrong type: no setting is meant to be infinite
  auto number = [](const toml::node& n) -> std::optional<double> {
    if (auto f = n.as_floating_point()) {
      if (std::isfinite(f->get())) return f->get();
      return std::nullopt;
    }
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    return std::nullopt;
  };
  if (auto v = number(*t->get(key))) return std::vector<double>{*v};
  if (auto arr = t->get_as<toml::array>(key)) {
    std::vector<double> out;
    for (const toml::node& n : *arr) {
      auto v = number(n);
      if (!v) break;
      out.push_back(*v);
    }
    if (out.size() == arr->size() && !out.empty()) return out;
  }
  throw InputError(
      fmt::format("{}'{}' must be a finite number or a non-empty array of finite numbers",
                  where(table, key), qualified(table, key)));
}

namespace {

// One value onto its parameter, read as the parameter's kind; errors name the file's line
// (the readers name it themselves; ParamSet's checks are prefixed here)
void apply_value(const ExperimentFile& file, const std::string& table, const std::string& name,
                 const toml::node& node, ParamSet& params) {
  const std::string at = file.where(table, name);
  const auto checked = [&](auto&& set) {
    try {
      set();
    } catch (const InputError& e) {
      throw InputError(at + e.what());
    }
  };
  switch (params.spec(name).kind) {
    case ParamKind::text: {
      std::string word = *file.string(table, name);
      return checked([&] { params.set_text(name, std::move(word)); });
    }
    case ParamKind::reals: {
      const toml::array* list = node.as_array();
      std::vector<double> values =
          list != nullptr && list->empty() ? std::vector<double>{} : *file.reals(table, name);
      return checked([&] { params.set_reals(name, std::move(values)); });
    }
    case ParamKind::texts: {
      std::vector<std::string> words = *file.strings(table, name, /*allow_empty=*/true);
      return checked([&] { params.set_texts(name, std::move(words)); });
    }
    default:
      break;
  }
  double value = 0.0;
  if (auto b = node.as_boolean()) {
    value = b->get() ? 1.0 : 0.0;
  } else if (auto i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (auto f = node.as_floating_point()) {
    value = f->get();
  } else {
    throw InputError(fmt::format("{}'{}' must be a number or a boolean", at, name));
  }
  checked([&] { params.set(name, value); });
}

}  // namespace

void ExperimentFile::apply(const std::string& table, ParamSet& params,
                           const std::vector<std::string>& elsewhere) const {
  const toml::table* t = find_table(impl_->root, table);
  if (t == nullptr) return;
  for (const auto& [key, node] : *t) {
    const std::string name(key.str());
    // sub-tables are the caller's to check (require_leaf / require_subtables_in); an
    // inline table where a value belongs is refused here
    if (const toml::table* sub = node.as_table()) {
      if (sub->is_inline()) {
        throw InputError(
            fmt::format("{}'{}' must be a value, not an inline table", where(table, name), name));
      }
      continue;
    }
    if (std::find(elsewhere.begin(), elsewhere.end(), name) != elsewhere.end()) continue;
    if (!params.has(name)) {
      std::string known;
      for (const ParamSpec& s : params.specs()) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError(fmt::format("{}unknown key '{}' in [{}] for {}; known keys: {}",
                                   where(table, name), name, table, params.owner(), known));
    }
    apply_value(*this, table, name, node, params);
  }
}

}  // namespace peglab
