#include "peglab/studies/transfer.hpp"

#include <fmt/format.h>

#include <map>

#include "peglab/core/errors.hpp"
#include "peglab/studies/landscape.hpp"
#include "peglab/studies/learning.hpp"
#include "peglab/studies/refinement.hpp"

namespace peglab {

TransferStudy::TransferStudy(const SuiteContext& context)
    : context_(context), learning_(*context.find<LearningStudy>("learning")) {
  context.file().require_leaf("transfer");
  context.file().require_keys_in("transfer", {});
}

int TransferStudy::reference_substeps() const {
  const auto* r = context_.find<StepRefinementStudy>("refinement");
  return r != nullptr ? r->reference_substeps() : 0;
}

std::vector<TableSpec> TransferStudy::tables() const {
  return {{"transfer",
           {{"grp", ColumnType::text},
            {"policy", ColumnType::text},
            {"source_backend", ColumnType::text},
            {"target_backend", ColumnType::text},
            {"learner", ColumnType::text},
            {"seed", ColumnType::integer},
            {"substeps", ColumnType::integer},
            {"role", ColumnType::text},
            {"success", ColumnType::integer},
            {"diverged", ColumnType::integer},
            {"cost", ColumnType::real}},
           {"grp", "source_backend", "target_backend", "learner", "seed", "substeps"}}};
}

Unit TransferStudy::transfer_unit(const LearningGroup& g, const std::string& source,
                                  const std::string& learner, std::uint64_t seed,
                                  const ResultStore& store) const {
  Unit u;
  u.key = fmt::format("transfer/{}/{}/{}/{}", g.name, source, learner, seed);
  u.kind = "transfer";
  const auto [theta, learned] =
      LearningStudy::learned_run(store, g.name, source, learner, seed, u.kind);
  LearningProblem problem = with_learner(g.base, *g.experiment, learner);
  // at the group's own step, and (with a refinement study) at the reference step
  std::vector<std::pair<int, std::string>> steps = {{0, "production"}};
  if (reference_substeps() > 0) steps.emplace_back(reference_substeps(), "reference");
  const double reference = reference_substeps();
  u.expected_cost = static_cast<double>(context_.backends().size()) *
                    (episode_cost(*g.base.task) +
                     (reference > 0 ? episode_cost(*g.base.task, reference_substeps()) : 0.0));
  u.run = [this, problem = std::move(problem), theta, learned, steps, group = g.name, source,
           learner, seed]() -> std::vector<StoreRows> {
    StoreRows rows("transfer");
    if (!learned) return {rows};  // only policies that learned the task on their engine
    for (const auto& [substeps, role] : steps) {
      const int used = substeps > 0 ? substeps : problem.task->episode().substeps;
      for (const std::string& target : context_.backends()) {
        ProblemRollouts rollouts(problem, &context_.catalog().backends.at(target), substeps);
        const RolloutSample s = rollouts.run(theta, StreamKey{seed}, true);
        rows.add({{"grp", group},
                  {"policy", problem.policy_name},
                  {"source_backend", source},
                  {"target_backend", target},
                  {"learner", learner},
                  {"seed", static_cast<long long>(seed)},
                  {"substeps", static_cast<long long>(used)},
                  {"role", role},
                  {"success", static_cast<long long>(rollouts.succeeded())},
                  {"diverged", static_cast<long long>(s.diverged)},
                  {"cost", s.diverged ? StoreValue{} : StoreValue{s.cost}}});
      }
    }
    return {rows};
  };
  return u;
}

long TransferStudy::dependent_count() const {
  long n = 0;
  for (const LearningGroup& g : learning_.groups()) {
    n +=
        static_cast<long>(context_.backends().size() * g.learners.size() * context_.seeds().size());
  }
  return n;
}

std::vector<Unit> TransferStudy::plan_dependent(const ResultStore& store) const {
  std::vector<Unit> units;
  for (const LearningGroup& g : learning_.groups()) {
    for (const std::string& source : context_.backends()) {
      for (const std::string& learner : g.learners) {
        for (std::uint64_t seed : context_.seeds()) {
          units.push_back(transfer_unit(g, source, learner, seed, store));
        }
      }
    }
  }
  return units;
}

void TransferStudy::export_csv(const ResultStore& store, const std::filesystem::path& csv) const {
  store.export_csv(
      "SELECT grp AS \"group\", source_backend, target_backend, policy, learner, seed, substeps, "
      "role, success, diverged, cost FROM transfer "
      "ORDER BY grp, source_backend, target_backend, learner, seed, substeps",
      (csv / "transfer.csv").string());
  store.export_csv(
      "SELECT grp AS \"group\", learner, source_backend, target_backend, role, substeps, "
      "COUNT(*) AS policies, SUM(success) AS successes FROM transfer GROUP BY grp, learner, "
      "source_backend, target_backend, role, substeps ORDER BY grp, learner, source_backend, "
      "target_backend, substeps",
      (csv / "transfer_summary.csv").string());
}

std::vector<FigureSpec> TransferStudy::figures(const ResultStore&) const {
  std::vector<FigureSpec> out = {
      {"transfer.png",
       "transfer_matrices",
       {"production"},
       "transfer: success of a policy learned on one engine on another, at the learning step"}};
  if (reference_substeps() > 0) {
    out.push_back({"transfer_reference.png",
                   "transfer_matrices",
                   {"reference"},
                   "transfer at the refinement's reference step"});
  }
  return out;
}

StudyEntry TransferStudy::entry() {
  StudyEntry e;
  e.name = "transfer";
  e.description =
      "every learned policy run noise-free on every engine, at the learning step and the "
      "refinement's reference step (on with learning groups; no keys)";
  e.order = 40;
  e.figures_module = "transfer_figures.py";
  e.figures_dir = builtin_figures_dir(PEGLAB_STUDY_SOURCE_DIR);
  e.load = [](SuiteContext& context) -> std::unique_ptr<Study> {
    const LearningStudy* learning = context.find<LearningStudy>("learning");
    if (learning == nullptr || learning->groups().empty()) return nullptr;
    return std::make_unique<TransferStudy>(context);
  };
  return e;
}

}  // namespace peglab
