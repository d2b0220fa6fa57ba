#include "peglab/learners/builtin.hpp"

#include "peglab/learners/cmaes.hpp"
#include "peglab/learners/finite_differences.hpp"
#include "peglab/learners/gaussian_search.hpp"
#include "peglab/learners/pi2.hpp"
#include "peglab/learners/reinforce.hpp"

namespace peglab {

namespace {
// Upper bounds on a batch (rollouts per update): far above any setting the seed or the
// experiment files use (5-60), low enough that a typo cannot queue days of rollouts.
constexpr int kMaxBatch = 10000;
constexpr int kMaxRepeats = 1000;  // FD's rollouts per estimate

// one estimate from n rollouts: a batch of n
void batch_of_size(ParamSet& p, int rollouts) { p.set("batch_size", rollouts); }

LearnerEntry fd_entry() {
  LearnerEntry fd;
  fd.name = "fd";
  fd.description =
      "Finite Differences (seed eq. 22-24): least-squares gradient from +-delta perturbations";
  fd.needs = SampleNeeds::cost;
  fd.params = {
      real_param("learning_rate", 1e-8, 0.0, 1e6, "eta in theta <- theta - eta g (Table 1)"),
      real_param("delta", 1.0, 1e-12, 1e6, "perturbation size (Table 1)"),
      integer_param("rollouts_per_estimate", 1, 1, kMaxRepeats,
                    "rollouts averaged into each J-hat(theta +- delta_i)"),
      integer_param("perturbation", 0, 0, 1,
                    "0 axis +-delta e_i (eq. 23), 1 random directions on the delta-sphere"),
      integer_param("perturbation_count", 0, 0, kMaxBatch,
                    "N rows of DeltaTheta, >= the parameter count; 0 = the parameter count"),
      real_param("divergence_penalty", 0.0, 0.0, 1e300,
                 "J-hat of an estimate with a diverged rollout; 0 = the batch's worst J-hat"),
      real_param("max_step", 0.0, 0.0, 1e300,
                 "longest update |delta theta| (direction kept; not in the seed); 0 = unbounded"),
  };
  fd.make = [](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    FiniteDifferencesConfig c;
    c.learning_rate = p.real("learning_rate");
    c.delta = p.real("delta");
    c.rollouts_per_estimate = p.integer("rollouts_per_estimate");
    c.perturbation = static_cast<Perturbation>(p.integer("perturbation"));
    c.perturbation_count = p.integer("perturbation_count");
    c.divergence_penalty = p.real("divergence_penalty");
    c.max_step = p.real("max_step");
    return std::make_unique<FiniteDifferences>(setup.initial, c, setup.key);
  };
  // one estimate from n rollouts: n / 2 random directions, each +-delta once
  fd.one_batch = [](ParamSet& p, int rollouts) {
    p.set("perturbation", 1);
    p.set("perturbation_count", rollouts / 2);
    p.set("rollouts_per_estimate", 1);
  };
  return fd;
}

LearnerEntry reinforce_entry() {
  LearnerEntry reinforce;
  reinforce.name = "reinforce";
  reinforce.description =
      "REINFORCE (seed eq. 25-32): likelihood-ratio gradient with a variance-reducing baseline";
  reinforce.needs = SampleNeeds::score;
  reinforce.params = {
      real_param("learning_rate", 1e-8, 0.0, 1e6, "eta in theta <- theta - eta g (Table 1)"),
      integer_param("batch_size", 5, 1, kMaxBatch, "K rollouts per update (Table 1, Fig. 5)"),
      integer_param("baseline", 1, 0, 2,
                    "0 none, 1 scalar (eq. 31), 2 per component (Peters & Schaal 2008)"),
      real_param("max_step", 0.0, 0.0, 1e300,
                 "longest update |delta theta| (direction kept; not in the seed); 0 = unbounded"),
  };
  reinforce.make = [](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    ReinforceConfig c;
    c.learning_rate = p.real("learning_rate");
    c.batch_size = p.integer("batch_size");
    c.baseline = static_cast<Baseline>(p.integer("baseline"));
    c.max_step = p.real("max_step");
    return std::make_unique<Reinforce>(setup.initial, c);
  };
  reinforce.one_batch = batch_of_size;
  return reinforce;
}

LearnerEntry pi2_entry() {
  LearnerEntry pi2;
  pi2.name = "pi2";
  pi2.description =
      "PI^2 (Theodorou et al. 2010): path-integral probability-weighted averaging, per DOF";
  pi2.needs = SampleNeeds::parameter_noise;
  pi2.params = {
      integer_param("batch_size", 5, 1, kMaxBatch, "K rollouts per update (Table 1, Fig. 5)"),
      real_param("h", 10.0, 0.0, 1e6, "eq. 54's sharpness of the path-cost weights (Table 1)"),
  };
  pi2.make = [](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    Pi2Config c;
    c.batch_size = p.integer("batch_size");
    c.h = p.real("h");
    c.control_cost = setup.control_cost;  // the R of [cost], not a second one
    c.groups = setup.groups;
    return std::make_unique<Pi2>(setup.initial, c);
  };
  pi2.one_batch = batch_of_size;
  return pi2;
}

// PI^BB and CEM: one Gaussian search, two weightings (gaussian_search.hpp)
LearnerEntry search_entry(SearchWeighting weighting) {
  const bool pibb = weighting == SearchWeighting::pi_bb;
  LearnerEntry e;
  e.name = pibb ? "pibb" : "cem";
  e.description = pibb ? "PI^BB (Stulp & Sigaud 2012): Gaussian search over theta, PI^2's "
                         "weights on whole-rollout costs, covariance adaptation"
                       : "cross-entropy method: Gaussian search over theta, the mean of the "
                         "e best samples, covariance adaptation";
  e.needs = SampleNeeds::cost;  // the samples are the exploration: rollouts run noise-free
  e.params = {
      integer_param("batch_size", 10, 2, kMaxBatch, "K samples of theta per update"),
      pibb ? real_param("h", 10.0, 0.0, 1e6, "sharpness of the weights exp(-h normalised C)")
           : integer_param("elites", 5, 1, kMaxBatch, "e best samples that share the weight"),
      real_param("variance", 0.01, 1e-12, 1e6, "Sigma_0 = variance I"),
      integer_param("covariance", 2, 0, 2,
                    "0 fixed, 1 decay (Sigma <- decay^2 Sigma), 2 adapt (reward-weighted)"),
      real_param("decay", 0.95, 1e-6, 1.0, "covariance = 1: the decay factor"),
      real_param("adaptation_rate", 0.3, 1e-6, 1.0,
                 "covariance = 2: weight of the new estimate against the old Sigma"),
      real_param("min_variance", 1e-8, 0.0, 1e6, "covariance = 2: added to the diagonal"),
  };
  e.make = [weighting](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    GaussianSearchConfig c;
    c.weighting = weighting;
    c.batch_size = p.integer("batch_size");
    if (weighting == SearchWeighting::pi_bb) {
      c.h = p.real("h");
    } else {
      c.elites = p.integer("elites");
    }
    c.variance = p.real("variance");
    c.covariance = static_cast<CovarianceUpdate>(p.integer("covariance"));
    c.decay = p.real("decay");
    c.adaptation_rate = p.real("adaptation_rate");
    c.min_variance = p.real("min_variance");
    return std::make_unique<GaussianSearch>(setup.initial, c, setup.key);
  };
  e.one_batch = batch_of_size;
  return e;
}

LearnerEntry cmaes_entry() {
  LearnerEntry cmaes;
  cmaes.name = "cmaes";
  cmaes.description =
      "CMA-ES (Hansen's tutorial 2016): rank-one and rank-mu covariance updates, cumulative "
      "step-size adaptation";
  cmaes.needs = SampleNeeds::cost;
  cmaes.params = {
      integer_param("population", 0, 0, kMaxBatch,
                    "lambda samples per update; 0: the default 4 + floor(3 ln n)"),
      real_param("sigma", 0.3, 1e-12, 1e6,
                 "sigma_0, the initial step size (C_0 = I); 0.3 by measurement (cmaes.hpp)"),
  };
  cmaes.make = [](const ParamSet& p, const LearnerSetup& setup) -> std::unique_ptr<Learner> {
    CmaesConfig c;
    c.population = static_cast<int>(p.integer("population"));
    c.sigma = p.real("sigma");
    return std::make_unique<Cmaes>(setup.initial, c, setup.key);
  };
  cmaes.one_batch = [](ParamSet& p, int rollouts) { p.set("population", rollouts); };
  return cmaes;
}

}  // namespace

void register_builtin_learners(Registry<LearnerEntry>& registry) {
  registry.add(fd_entry());
  registry.add(reinforce_entry());
  registry.add(pi2_entry());
  registry.add(search_entry(SearchWeighting::pi_bb));
  registry.add(search_entry(SearchWeighting::cem));
  registry.add(cmaes_entry());
}

}  // namespace peglab
