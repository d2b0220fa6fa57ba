#include "friction_sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <tuple>

#include "peglab/core/errors.hpp"
#include "peglab/stats/compare.hpp"
#include "peglab/stats/stats.hpp"
#include "peglab/studies/learning.hpp"

namespace peglab_example {
namespace {

using namespace peglab;

const std::vector<double> kDefaultScales = {0.5, 0.75, 1.0, 1.5, 2.0};

// A group's task parameters whose name says friction: what the sweep scales by default
std::vector<std::string> friction_params(const LearningProblem& p) {
  std::vector<std::string> out;
  for (const ParamSpec& spec : p.task_entry->params) {
    if (spec.kind == ParamKind::real && spec.name.find("friction") != std::string::npos) {
      out.push_back(spec.name);
    }
  }
  return out;
}

// One group's sweep: its parameters and the problem at each scale, made when the study
// loads so that a scaled value out of its range is refused before any work
struct GroupSweep {
  const LearningGroup* group = nullptr;
  std::vector<std::string> params;
  std::vector<LearningProblem> at_scale;  // the group's base problem, one per scale
};

class FrictionSweep final : public Study {
 public:
  explicit FrictionSweep(const SuiteContext& context);
  std::vector<TableSpec> tables() const override;
  long dependent_count() const override;
  std::vector<Unit> plan_dependent(const ResultStore& store) const override;
  void export_csv(const ResultStore& store, const std::filesystem::path& csv) const override;
  std::vector<FigureSpec> figures(const ResultStore&) const override {
    return {{"friction_sweep.png", "success_against_scale", {}, ""}};
  }
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  GroupSweep sweep_of(const LearningGroup& g, const std::vector<std::string>& params) const;
  Unit sweep_unit(const GroupSweep& s, const std::string& backend, const std::string& learner,
                  std::uint64_t seed, const ResultStore& store) const;
  Finding report_case(const ResultStore& store, const std::string& group,
                      const std::string& backend, const std::string& learner,
                      ReportWriter& out) const;

  const SuiteContext& context_;
  const LearningStudy& learning_;
  std::vector<double> scales_;
  std::vector<GroupSweep> sweeps_;
};

FrictionSweep::FrictionSweep(const SuiteContext& context)
    : context_(context), learning_(*context.find<LearningStudy>("learning")) {
  const ExperimentFile& file = context.file();
  file.require_leaf("friction_sweep");
  file.require_keys_in("friction_sweep", {"groups", "scales", "params"});
  scales_ = file.reals("friction_sweep", "scales").value_or(kDefaultScales);
  if (scales_.empty()) {
    throw InputError(file.where("friction_sweep", "scales") + "'scales' lists no scale");
  }
  for (const double s : scales_) {
    if (!(s > 0.0)) {
      throw InputError(file.where("friction_sweep", "scales") +
                       fmt::format("scale {} is not positive", s));
    }
  }
  require_unique(file, "friction_sweep", "scales", scales_);
  const auto params = file.strings("friction_sweep", "params");
  for (const LearningGroup* g : learning_.groups_of(file, "friction_sweep")) {
    try {
      sweeps_.push_back(sweep_of(*g, params.value_or(friction_params(g->base))));
    } catch (const InputError& e) {
      throw InputError(file.where("friction_sweep", params ? "params" : "scales") + "group '" +
                       g->name + "': " + e.what());
    }
  }
}

GroupSweep FrictionSweep::sweep_of(const LearningGroup& g,
                                   const std::vector<std::string>& params) const {
  if (params.empty()) {
    throw InputError(
        fmt::format("task '{}' has no parameter named *friction*: list the ones to "
                    "scale in 'params'",
                    g.base.task_name));
  }
  GroupSweep s{&g, params, {}};
  for (const double scale : scales_) {
    std::vector<std::pair<std::string, double>> values;
    for (const std::string& p : params) {
      if (!g.base.task_params.has(p)) {
        throw InputError(fmt::format("task '{}' has no parameter '{}'", g.base.task_name, p));
      }
      values.emplace_back(p, scale * g.base.task_params.real(p));
    }
    s.at_scale.push_back(with_task_params(g.base, values));
  }
  return s;
}

std::vector<TableSpec> FrictionSweep::tables() const {
  return {{"friction_sweep",
           {{"grp", ColumnType::text},
            {"policy", ColumnType::text},
            {"backend", ColumnType::text},
            {"learner", ColumnType::text},
            {"seed", ColumnType::integer},
            {"scale", ColumnType::real},
            {"success", ColumnType::integer},
            {"diverged", ColumnType::integer},
            {"cost", ColumnType::real}},
           {"grp", "backend", "learner", "seed", "scale"}}};
}

long FrictionSweep::dependent_count() const {
  long n = 0;
  for (const GroupSweep& s : sweeps_) {
    n += static_cast<long>(context_.backends().size() * s.group->learners.size() *
                           context_.seeds().size());
  }
  return n;
}

// The learned policy of one learning run, noise-free on its own engine at every scale
Unit FrictionSweep::sweep_unit(const GroupSweep& s, const std::string& backend,
                               const std::string& learner, std::uint64_t seed,
                               const ResultStore& store) const {
  Unit u;
  const LearningGroup& g = *s.group;
  u.key = fmt::format("friction_sweep/{}/{}/{}/{}", g.name, backend, learner, seed);
  u.kind = "friction_sweep";
  const auto [theta, learned] =
      LearningStudy::learned_run(store, g.name, backend, learner, seed, u.kind);
  std::vector<LearningProblem> problems;
  for (const LearningProblem& p : s.at_scale) {
    problems.push_back(on_backend(with_learner(p, *g.experiment, learner),
                                  context_.catalog().backends.at(backend)));
  }
  u.expected_cost = static_cast<double>(scales_.size()) * episode_cost(*g.base.task);
  u.run = [this, problems = std::move(problems), theta, learned, group = g.name, backend, learner,
           seed]() -> std::vector<StoreRows> {
    StoreRows rows("friction_sweep");
    if (!learned) return {rows};  // only policies that learned at the nominal friction
    for (std::size_t i = 0; i < problems.size(); ++i) {
      ProblemRollouts rollouts(problems[i]);
      const RolloutSample r = rollouts.run(theta, StreamKey{seed}, true);
      rows.add({{"grp", group},
                {"policy", problems[i].policy_name},
                {"backend", backend},
                {"learner", learner},
                {"seed", static_cast<long long>(seed)},
                {"scale", scales_[i]},
                {"success", static_cast<long long>(rollouts.succeeded())},
                {"diverged", static_cast<long long>(r.diverged)},
                {"cost", r.diverged ? StoreValue{} : StoreValue{r.cost}}});
    }
    return {rows};
  };
  return u;
}

std::vector<Unit> FrictionSweep::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  for (const GroupSweep& s : sweeps_) {
    for (const std::string& backend : context_.backends()) {
      for (const std::string& learner : s.group->learners) {
        for (const std::uint64_t seed : context_.seeds()) {
          units.push_back(sweep_unit(s, backend, learner, seed, store));
        }
      }
    }
  }
  return units;
}

void FrictionSweep::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", policy, backend, learner, seed, scale, success, diverged, cost "
      "FROM friction_sweep ORDER BY grp, backend, learner, seed, scale",
      (csv / "friction_sweep.csv").string());
  const std::filesystem::path path = csv / "friction_sweep_summary.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw RunError("cannot write '" + path.string() + "'");
  fmt::print(f, "group,backend,learner,scale,successes,policies,rate,wilson_low,wilson_high\n");
  for (const auto& row : store.query(
           "SELECT grp, backend, learner, scale, sum(success), count(*) FROM friction_sweep "
           "GROUP BY grp, backend, learner, scale ORDER BY grp, backend, learner, scale")) {
    const int k = std::stoi(row[4]), n = std::stoi(row[5]);
    const auto [lo, hi] = wilson_interval(k, n);
    fmt::print(f, "{},{},{},{},{},{},{},{},{}\n", row[0], row[1], row[2], row[3], k, n,
               static_cast<double>(k) / n, lo, hi);
  }
  if (std::fclose(f) != 0) throw RunError("cannot write '" + path.string() + "'");
}

void FrictionSweep::report(const ResultStore& store, ReportWriter& out) const {
  out.line("## Friction sweep (the example plugin's study)");
  out.line();
  std::string scaled;
  for (const GroupSweep& s : sweeps_) {
    scaled += fmt::format("{}{}: {}", scaled.empty() ? "" : "; ", s.group->name,
                          fmt::join(s.params, ", "));
  }
  out.line(fmt::format(
      "Every policy that learned the task on its engine, run noise-free on that engine with "
      "the task's friction coefficients ({}) multiplied by each scale. Per scale: the "
      "policies that still succeed, with the Wilson 95% interval. The claim \"robust to "
      "friction\" is tested per case (verdicts under \"Findings\"): for it, every scale "
      "succeeds more than half of the time; against it, some scale less (one-sided exact "
      "binomial tests; intersection-union for, Bonferroni against). Data: "
      "`csv/friction_sweep.csv`, `csv/friction_sweep_summary.csv`.",
      scaled));
  out.line();
  out.line(fmt::format("| group | engine | learner | {} | p for, against (unadjusted) |",
                       fmt::join(scales_, " | ")));
  std::string rule = "|---|---|---|";
  for (std::size_t i = 0; i <= scales_.size(); ++i) rule += "---|";
  out.line(rule);
  std::vector<Finding> family;
  for (const GroupSweep& s : sweeps_) {
    for (const std::string& backend : context_.backends()) {
      for (const std::string& learner : s.group->learners) {
        family.push_back(report_case(store, s.group->name, backend, learner, out));
      }
    }
  }
  out.claims(std::move(family));
  out.line();
  out.figure("friction_sweep.png", "policies that still succeed against the friction scale");
}

Finding FrictionSweep::report_case(const ResultStore& store, const std::string& group,
                                   const std::string& backend, const std::string& learner,
                                   ReportWriter& out) const {
  std::map<double, std::pair<int, int>> by_scale;
  for (const auto& row : store.query(
           fmt::format("SELECT scale, sum(success), count(*) FROM friction_sweep WHERE grp = '{}' "
                       "AND backend = '{}' AND learner = '{}' GROUP BY scale",
                       group, backend, learner))) {
    by_scale[std::stod(row[0])] = {std::stoi(row[1]), std::stoi(row[2])};
  }
  std::string cells;
  std::vector<Comparison> parts;
  int policies = 0;
  for (const double scale : scales_) {
    const auto it = by_scale.find(scale);
    const auto [k, n] = it == by_scale.end() ? std::pair<int, int>{0, 0} : it->second;
    const auto [lo, hi] = wilson_interval(k, n);
    if (n > 0) parts.push_back(compare_rate_to(k, n, 0.5));
    policies = std::max(policies, n);
    cells += n == 0 ? " – |" : fmt::format(" {}/{} [{:.2f}, {:.2f}] |", k, n, lo, hi);
  }
  Finding f;
  f.claim = fmt::format("the learned policies are robust to friction (×{} to ×{})", scales_.front(),
                        scales_.back());
  f.engine = backend;
  f.scope = group + ", " + learner;
  f.test =
      "every scale succeeds more than half of the time (one-sided exact binomial tests, "
      "intersection-union); against: some scale less (Bonferroni)";
  if (!parts.empty()) {
    const Comparison c = all_of(parts, f.test);
    f.p_for = c.p_for;
    f.p_against = c.p_against;
  }
  f.effect = "successes per scale in \"Friction sweep\"";
  f.sample = fmt::format("{} learned policies", policies);
  out.line(fmt::format("| {} | {} | {} |{} {}, {} |", group, backend, learner, cells,
                       p_text(f.p_for), p_text(f.p_against)));
  return f;
}

}  // namespace

StudyEntry friction_sweep_study() {
  StudyEntry e;
  e.name = "friction_sweep";
  e.description =
      "[friction_sweep]: every learned policy again with the task's friction scaled (example "
      "plugin)";
  e.keys = {texts_param("groups", {}, {}, 1, 100, "learning groups (default: all)"),
            reals_param("scales", kDefaultScales, 1e-6, 1e6, 1, 100,
                        "factors on the friction coefficients"),
            texts_param("params", {}, {}, 1, 100,
                        "task parameters to scale (default: those named *friction*)")};
  e.figures_module = "friction_sweep_figures.py";  // beside the plugin's library
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    if (!context.file().has_table("friction_sweep")) return nullptr;
    (void)LearningStudy::required(context, "friction_sweep", "reruns learned policies");
    return std::make_unique<FrictionSweep>(context);
  };
  return e;
}

}  // namespace peglab_example
