// `peglab list`: every entry of the catalog, where it came from, and the loaded plugins.

#include "peglab/commands/list.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "command.hpp"
#include "peglab/core/params.hpp"

namespace peglab {
namespace {

// Where an entry came from, for `peglab list`: built in, or the plugin's path
template <class Entry>
std::string origin_note(const Registry<Entry>& registry, const Entry& e) {
  const std::string origin = registry.origin(e.name);
  return origin == Registry<Entry>::kBuiltIn ? std::string() : "  [" + origin + "]";
}

}  // namespace

void print_list(const Catalog& catalog, bool with_params) {
  fmt::print("backends:\n");
  for (const BackendEntry& b : catalog.backends.entries()) {
    fmt::print("  {:<16} {}{}\n", b.name, b.description, origin_note(catalog.backends, b));
    if (with_params && b.built) fmt::print("{}", b.default_settings().describe());
  }
  fmt::print("tasks:\n");
  for (const TaskEntry& t : catalog.tasks.entries()) {
    fmt::print("  {:<16} {}{}\n", t.name, t.description, origin_note(catalog.tasks, t));
    if (with_params) fmt::print("{}", t.default_params().describe());
  }
  fmt::print("policies:\n");
  for (const PolicyEntry& p : catalog.policies.entries()) {
    fmt::print("  {:<16} {}{}{}\n", p.name, p.description,
               p.is_learnable() ? "" : " (not learnable)", origin_note(catalog.policies, p));
    if (with_params) fmt::print("{}", p.default_params().describe());
  }
  fmt::print("learners (experiment files' [learner.<name>]; what each needs of a rollout):\n");
  for (const LearnerEntry& l : catalog.learners.entries()) {
    fmt::print("  {:<16} {}{}\n", l.name, l.description, origin_note(catalog.learners, l));
    if (with_params) {
      fmt::print("  {:<24} {}\n", "(needs)", describe_needs(l.needs));
      fmt::print("{}", l.default_params().describe());
    }
  }
  fmt::print("studies (suite files' tables, in the order a suite runs them):\n");
  std::vector<const StudyEntry*> studies;
  for (const StudyEntry& s : catalog.studies.entries()) studies.push_back(&s);
  std::stable_sort(studies.begin(), studies.end(),
                   [](const StudyEntry* a, const StudyEntry* b) { return a->order < b->order; });
  for (const StudyEntry* study : studies) {
    const StudyEntry& s = *study;
    fmt::print("  {:<16} {}{}\n", s.name, s.description, origin_note(catalog.studies, s));
    if (with_params && !s.keys.empty()) {
      fmt::print("{}", ParamSet("study '" + s.name + "'", s.keys).describe());
    }
  }
  if (catalog.plugins.empty()) {
    fmt::print("plugins: none loaded (entries above are built in)\n");
  } else {
    fmt::print("plugins (entries from one are marked [plugin PATH]; the others are built in):\n");
    for (const PluginRecord& r : catalog.plugins) {
      fmt::print("  {}\n    built for peglab {}, sha256 {}, named by {}\n", r.path, r.built_for,
                 r.sha256, r.named_by);
    }
  }
}

CommandSpec list_command() {
  return {"list", "list backends, tasks, policies, learners and suite studies",
          [](CLI::App& app) -> CommandRun {
            auto with_params = std::make_shared<bool>(false);
            app.add_flag("--params", *with_params,
                         "also list every parameter with default and range (a study: its keys)");
            return [with_params](CommandContext& c) {
              print_list(c.catalog, *with_params);
              return 0;
            };
          }};
}

}  // namespace peglab
