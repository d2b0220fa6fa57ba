#include "peglab/experiments/plugins.hpp"

#include <filesystem>

#include "peglab/experiments/experiment_file.hpp"
#include "peglab/plugin/loader.hpp"

namespace peglab {
namespace {

namespace fs = std::filesystem;

void load_declared(Catalog& catalog, const ExperimentFile& file, const std::string& table) {
  const auto paths = file.strings(table, "plugins", /*allow_empty=*/true);
  if (!paths) return;
  std::string where = file.where(table, "plugins");  // "<file>:<line>: "
  where = where.substr(0, where.size() - 2) + ": [" + table + "] plugins";
  const fs::path folder = fs::path(file.path()).parent_path();
  for (const std::string& p : *paths) {
    if (p.empty()) throw InputError(where + ": an empty plugin path");
    load_plugin(catalog, (folder / p).lexically_normal().string(), where);
  }
}

// A path that is no readable file is left to the file's own loader, which says so in its words
bool readable_file(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

}  // namespace

void load_experiment_plugins(Catalog& catalog, const std::string& path,
                             const std::vector<std::string>& sets) {
  if (!readable_file(path)) return;
  ExperimentFile file = ExperimentFile::load(path);
  for (const std::string& assignment : sets) file.set(assignment);
  load_declared(catalog, file, "experiment");
}

void load_suite_plugins(Catalog& catalog, const std::string& path) {
  if (!readable_file(path)) return;
  const ExperimentFile file = ExperimentFile::load(path);
  load_declared(catalog, file, "suite");
  const fs::path folder = fs::path(path).parent_path();
  std::vector<std::string> tables;
  for (const std::string& name : file.subtables("learning")) tables.push_back("learning." + name);
  tables.insert(tables.end(), {"landscape", "refinement"});
  for (const std::string& table : tables) {
    // a missing or mistyped 'experiment' is reported by the suite loader, at its line
    std::optional<std::string> experiment;
    try {
      experiment = file.string(table, "experiment");
    } catch (const InputError&) {
      continue;
    }
    if (!experiment) continue;
    const std::string resolved = (folder / *experiment).lexically_normal().string();
    load_experiment_plugins(catalog, resolved);
  }
}

}  // namespace peglab
