#include "peglab/study/study.hpp"

#include <fmt/format.h>

#include <sstream>

#include "peglab/core/errors.hpp"
#include "suite_spec.hpp"

namespace peglab {

SuiteContext::SuiteContext(const Catalog& catalog, std::shared_ptr<const ExperimentFile> suite_file,
                           std::vector<std::string> backends, std::vector<std::uint64_t> seeds)
    : catalog_(catalog),
      file_(std::move(suite_file)),
      backends_(std::move(backends)),
      seeds_(std::move(seeds)) {}

std::filesystem::path SuiteContext::folder() const {
  return std::filesystem::path(file_->path()).parent_path();
}

std::shared_ptr<ExperimentFile> SuiteContext::experiment(const std::string& table,
                                                         std::string& resolved) const {
  const auto rel = file_->string(table, "experiment");
  if (!rel) throw InputError(file_->where(table, "") + "[" + table + "] needs 'experiment'");
  resolved = (folder() / *rel).lexically_normal().string();
  return std::make_shared<ExperimentFile>(ExperimentFile::load(resolved));
}

void SuiteContext::add(std::string name, std::unique_ptr<Study> study) {
  studies_.emplace_back(std::move(name), std::move(study));
}

bool stop_requested() { return suite_detail::g_stop.load(); }
const std::atomic<bool>& suite_stop_flag() { return suite_detail::g_stop; }

double episode_cost(const Task& task, int substeps) {
  const EpisodeSpec& e = task.episode();
  return static_cast<double>(e.horizon) * (substeps > 0 ? substeps : e.substeps);
}

ParamSet read_numbers(const ExperimentFile& file, const std::string& table,
                      std::vector<ParamSpec> specs) {
  ParamSet p("[" + table + "]", std::move(specs));
  for (const ParamSpec& spec : p.specs()) {
    if (!is_number(spec.kind) || !file.has_key(table, spec.name)) continue;
    double value = 0.0;
    if (spec.kind == ParamKind::boolean) {
      value = *file.boolean(table, spec.name) ? 1.0 : 0.0;
    } else {
      const auto v = file.reals(table, spec.name);
      if (v->size() != 1) throw InputError(file.where(table, spec.name) + "expected a number");
      value = v->front();
    }
    try {
      p.set(spec.name, value);
    } catch (const InputError& e) {
      throw InputError(file.where(table, spec.name) + e.what());
    }
  }
  return p;
}

std::string builtin_figures_dir(const std::string& source_dir) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path installed =
      exe.parent_path().parent_path() / PEGLAB_INSTALLED_FIGURES_DIR;
  if (!ec && std::filesystem::exists(installed / "plot_suite.py", ec)) return installed.string();
  return source_dir;
}

std::string join_theta(const Eigen::VectorXd& theta) {
  std::string out;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    out += fmt::format("{}{}", i ? ";" : "", theta[i]);
  }
  return out;
}

Eigen::VectorXd split_theta(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ';')) values.push_back(std::stod(part));
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace peglab
