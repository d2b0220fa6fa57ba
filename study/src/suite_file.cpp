// A suite file as loaded: [suite] (description, engines, seeds, plugins) and each study
// the file asks for, in the studies' order; then the plan: every study's units with ids.

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "peglab/core/errors.hpp"
#include "peglab/plugin/loader.hpp"
#include "suite_spec.hpp"

namespace peglab::suite_detail {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a suite file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the suite file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The registry's studies in the order a suite loads them: by StudyEntry::order, then name
std::vector<const StudyEntry*> ordered_studies(const Catalog& catalog) {
  std::vector<const StudyEntry*> entries;
  for (const StudyEntry& e : catalog.studies.entries()) entries.push_back(&e);
  std::stable_sort(entries.begin(), entries.end(),
                   [](const StudyEntry* a, const StudyEntry* b) { return a->order < b->order; });
  return entries;
}

// [suite] backends (default: every built one) and seeds (default: 1)
std::pair<std::vector<std::string>, std::vector<std::uint64_t>> engines_and_seeds(
    const Catalog& catalog, const ExperimentFile& file) {
  std::vector<std::string> all_built;
  for (const BackendEntry& b : catalog.backends.entries()) {
    if (b.built) all_built.push_back(b.name);
  }
  const std::vector<std::string> backends = file.strings("suite", "backends").value_or(all_built);
  for (const std::string& b : backends) {
    const BackendEntry* e = catalog.backends.find(b);
    if (e == nullptr) {
      throw InputError(file.where("suite", "backends") + "unknown backend '" + b +
                       "'; known backends: " + catalog.backends.known_names());
    }
    if (!e->built) {
      throw InputError(file.where("suite", "backends") + "backend '" + b +
                       "' was not built into this peglab: " + e->missing_hint);
    }
  }
  require_unique(file, "suite", "backends", backends);
  std::vector<std::uint64_t> seeds;
  for (std::int64_t s : file.integers("suite", "seeds").value_or(std::vector<std::int64_t>{1})) {
    if (s < 0) throw InputError(file.where("suite", "seeds") + "seeds must be >= 0");
    seeds.push_back(static_cast<std::uint64_t>(s));
  }
  require_unique(file, "suite", "seeds", seeds);
  return {backends, seeds};
}

// The file's tables: [suite] and one per study (a study may own [name.<sub>] tables)
void check_tables(const Catalog& catalog, const ExperimentFile& file) {
  std::vector<std::string> known = {"suite"};
  for (const StudyEntry* e : ordered_studies(catalog)) known.push_back(e->name);
  file.require_subtables_in("", known);
  file.require_keys_in("", {});
  file.require_leaf("suite");
  file.require_keys_in("suite", {"description", "backends", "seeds", "plugins"});
}

// What the results depend on: the suite file, then each study's input files (each label
// once), and the files once each with everything that uses them (the appendix)
void record_inputs(SuiteSpec& spec, const ExperimentFile& file) {
  spec.inputs.emplace_back("the suite file '" + spec.path + "'", file.canonical());
  for (const auto& [name, study] : spec.context->studies()) {
    for (const StudyInput& in : study->inputs()) {
      const std::string label = "'" + in.path + "' (named by " + in.used_by + ")";
      if (std::none_of(spec.inputs.begin(), spec.inputs.end(),
                       [&](const auto& i) { return i.first == label; })) {
        spec.inputs.emplace_back(label, in.canonical);
      }
      const auto same = std::find_if(spec.files.begin(), spec.files.end(),
                                     [&](const StudyInput& f) { return f.path == in.path; });
      if (same == spec.files.end()) {
        spec.files.push_back(in);
      } else if (same->used_by.find(in.used_by) == std::string::npos) {
        same->used_by += ", " + in.used_by;
      }
    }
    for (TableSpec& t : study->tables()) spec.tables.push_back(std::move(t));
  }
}

void identify(std::vector<PlannedUnit>& units, const std::string& digest) {
  for (PlannedUnit& u : units) u.id = sha256_of_text(digest + "\n" + u.key());
}

}  // namespace

SuiteSpec load_suite(const Catalog& catalog, const std::string& path) {
  SuiteSpec spec;
  spec.path = path;
  spec.text = read_text(path);
  auto file = std::make_shared<ExperimentFile>(ExperimentFile::parse(spec.text, path));
  check_tables(catalog, *file);
  spec.description = file->string("suite", "description").value_or("");
  auto [backends, seeds] = engines_and_seeds(catalog, *file);
  spec.context =
      std::make_shared<SuiteContext>(catalog, file, std::move(backends), std::move(seeds));
  for (const StudyEntry* entry : ordered_studies(catalog)) {
    if (std::unique_ptr<Study> study = entry->load(*spec.context)) {
      spec.context->add(entry->name, std::move(study));
    }
  }
  spec.plugins = catalog.plugins;
  record_inputs(spec, *file);
  return spec;
}

std::string suite_digest(const SuiteSpec& spec) {
  std::string text = "peglab " PEGLAB_VERSION "\n";
  for (const auto& [name, canonical] : spec.inputs) {
    text += fmt::format("input {}\n{}\n{}\n", name, canonical.size(), canonical);
  }
  for (const PluginRecord& p : spec.plugins) text += "plugin " + p.path + " " + p.sha256 + "\n";
  return sha256_of_text(text);
}

std::vector<PlannedUnit> plan_independent(const SuiteSpec& spec) {
  std::vector<PlannedUnit> units;
  for (const auto& [name, study] : spec.context->studies()) {
    for (Unit& u : study->plan_independent()) units.push_back({std::move(u), "", 1});
  }
  identify(units, suite_digest(spec));
  return units;
}

std::vector<PlannedUnit> plan_dependent(const SuiteSpec& spec, const ResultStore& store,
                                        const std::set<std::string>& finished) {
  std::vector<PlannedUnit> units;
  for (const auto& [name, study] : spec.context->studies()) {
    for (Unit& u : study->plan_dependent(store)) {
      if (finished.count(u.key) == 0) units.push_back({std::move(u), "", 2});
    }
  }
  identify(units, suite_digest(spec));
  return units;
}

long dependent_count(const SuiteSpec& spec) {
  long n = 0;
  for (const auto& [name, study] : spec.context->studies()) n += study->dependent_count();
  return n;
}

}  // namespace peglab::suite_detail
