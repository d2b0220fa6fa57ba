// After both phases: every study's CSVs and files, the figures, the report.

#include <fmt/format.h>

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>

#include "peglab/core/errors.hpp"
#include "peglab/experiments/process.hpp"
#include "suite_spec.hpp"

namespace peglab::suite_detail {
namespace {

namespace fs = std::filesystem;

// The figure driver: the one given, else an installed peglab's (<prefix>/share/peglab/
// figures, the executable being <prefix>/bin/peglab), else this source tree's
fs::path figure_driver(const FinishInputs& inputs) {
  if (!inputs.plot_script.empty()) return inputs.plot_script;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed =
      exe.parent_path().parent_path() / PEGLAB_INSTALLED_FIGURES_DIR / "plot_suite.py";
  if (!ec && fs::exists(installed)) return installed;
  return fs::path(PEGLAB_SOURCE_FIGURES_DIR) / "plot_suite.py";
}

// figures.toml: every figure of every study, with the module that draws it
void write_manifest(const SuiteSpec& spec, const ResultStore& store, const fs::path& path) {
  toml::array figures;
  for (const auto& [name, study] : spec.context->studies()) {
    const StudyEntry& entry = spec.context->catalog().studies.at(name);
    for (const FigureSpec& f : study->figures(store)) {
      toml::array args;
      for (const std::string& a : f.args) args.push_back(a);
      const fs::path module = fs::path(entry.figures_dir) / entry.figures_module;
      figures.push_back(toml::table{{"study", name},
                                    {"file", f.file},
                                    {"module", module.string()},
                                    {"function", f.function},
                                    {"args", args}});
    }
  }
  std::ofstream out(path);
  out << "# the figures of this suite's studies: plot_suite.py draws each from csv/\n"
      << toml::table{{"figure", figures}} << "\n";
  if (!out) throw RunError("cannot write '" + path.string() + "'");
}

}  // namespace

std::string make_figures(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                         const FinishInputs& inputs) {
  const fs::path dir(out);
  write_manifest(spec, store, dir / "figures.toml");
  const fs::path script = figure_driver(inputs);
  const std::vector<std::string> argv = {inputs.python, script.string(),
                                         "--csv",       (dir / "csv").string(),
                                         "--figures",   (dir / "figures").string(),
                                         "--manifest",  (dir / "figures.toml").string()};
  const std::string command = shell_quoted(argv);
  if (!fs::exists(script)) {
    return "the figure script " + script.string() +
           " was not found; to make the figures run: " + command;
  }
  if (run_program({inputs.python, "-c", "import matplotlib"}, true, &g_stop) != 0) {
    return fmt::format(
        "matplotlib is not available to {} (Debian: apt-get install python3-matplotlib); the "
        "data are in csv/; to make the figures run: {}",
        inputs.python, command);
  }
  fmt::print("figures: {}\n", command);
  std::fflush(stdout);  // before the script writes to the same stream
  if (run_program(argv, false, &g_stop) != 0) {
    return "the figure script failed; the data are in csv/; rerun: " + command;
  }
  return "";
}

void finish_suite(const SuiteSpec& spec, const ResultStore& store, const std::string& out,
                  const FinishInputs& inputs) {
  const fs::path dir(out);
  fs::create_directories(dir / "csv");
  for (const auto& [name, study] : spec.context->studies()) study->export_csv(store, dir / "csv");
  for (const auto& [name, study] : spec.context->studies()) study->write_files(store, dir);
  const std::string note = make_figures(spec, store, out, inputs);
  write_report(spec, store, out, inputs, note);
}

}  // namespace peglab::suite_detail
