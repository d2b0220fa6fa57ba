#pragma once
// Name -> entry tables for backends, tasks, policies and learners. Entries are added by
// explicit register_builtin_*() calls (no static initialisers) or by a plugin's entry point
// (peglab/plugin/plugin.hpp), each with its origin, so that `peglab list` can say where an
// entry came from and a name registered twice is refused naming both. An unknown name is
// an InputError that lists the known names.

#include <algorithm>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "peglab/core/errors.hpp"

namespace peglab {

/// Entry must have `std::string name` and `std::string description` members.
template <class Entry>
class Registry {
 public:
  /// kind names what the registry holds in messages, e.g. "backend".
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  /// The origin of the built-in entries, and the default of add().
  static constexpr const char* kBuiltIn = "built-in";

  /// Adds entry; origin says where it came from ("built-in", "plugin /path/libx.so").
  /// InputError if the name is empty or already registered (naming both origins).
  void add(Entry entry, std::string origin = kBuiltIn) {
    if (entry.name.empty()) {
      throw InputError("a " + kind_ + " with an empty name cannot be registered (from " + origin +
                       ")");
    }
    if (find(entry.name) != nullptr) {
      throw InputError(kind_ + " '" + entry.name + "' is registered twice: by " +
                       origins_.at(entry.name) + " and by " + origin);
    }
    origins_.emplace(entry.name, std::move(origin));
    entries_.push_back(std::move(entry));
    std::sort(entries_.begin(), entries_.end(),
              [](const Entry& a, const Entry& b) { return a.name < b.name; });
  }

  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }

  /// The entry called name, or InputError "unknown <kind> 'x'; known <kinds>: a, b".
  const Entry& at(std::string_view name) const {
    if (const Entry* e = find(name)) return *e;
    throw InputError("unknown " + kind_ + " '" + std::string(name) + "'; known " + plural() + ": " +
                     known_names());
  }

  /// "backends", "policies": the kind in the plural, for messages
  std::string plural() const {
    if (kind_.size() > 1 && kind_.back() == 'y') return kind_.substr(0, kind_.size() - 1) + "ies";
    return kind_ + "s";
  }

  std::string known_names() const {
    std::string out;
    for (const Entry& e : entries_) {
      if (!out.empty()) out += ", ";
      out += e.name;
    }
    return out.empty() ? std::string("(none)") : out;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  /// Where the entry called name came from (see add()); "" for an unknown name.
  std::string origin(std::string_view name) const {
    const auto it = origins_.find(std::string(name));
    return it == origins_.end() ? std::string() : it->second;
  }
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
  std::map<std::string, std::string> origins_;
};

}  // namespace peglab
