// Evaluations peglab's CMA-ES needs to reach f < 1e-8 on sphere, ellipsoid and Rosenbrock
// in 2, 5 and 10 dimensions, one CSV row per (function, n, seed). compare_cmaes.py runs
// Debian's python3-cmaes on the same problems and compares the two distributions.
// Usage: peglab_cmaes_evaluations SEEDS (seeds 1..SEEDS)
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "peglab/learners/cmaes.hpp"

namespace {

using peglab::RolloutSample;

double sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

// condition number 1e6: axis scales 10^(6 (i - 1)/(n - 1))
double ellipsoid(const Eigen::VectorXd& x) {
  double f = 0.0;
  const auto n = x.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    f += std::pow(10.0, 6.0 * static_cast<double>(i) / static_cast<double>(n - 1)) * x[i] * x[i];
  }
  return f;
}

double rosenbrock(const Eigen::VectorXd& x) {
  double f = 0.0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    f += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  constexpr double kTarget = 1e-8;
  constexpr long kBudget = 100000;
  fmt::print("function,n,seed,evaluations\n");
  struct Problem {
    const char* name;
    double (*f)(const Eigen::VectorXd&);
    double start;  // m_0 = start (1, ..., 1)
    double sigma;
  };
  for (const Problem& p :
       {Problem{"sphere", sphere, 3.0, 1.0}, Problem{"ellipsoid", ellipsoid, 3.0, 1.0},
        Problem{"rosenbrock", rosenbrock, 0.0, 0.5}}) {
    for (int n : {2, 5, 10}) {
      for (int seed = 1; seed <= seeds; ++seed) {
        peglab::CmaesConfig c;
        c.sigma = p.sigma;
        peglab::Cmaes es(Eigen::VectorXd::Constant(n, p.start), c,
                         peglab::StreamKey{static_cast<std::uint64_t>(seed), 0, 0, 0});
        long evaluations = 0, reached = -1;
        while (evaluations < kBudget && reached < 0) {
          const std::vector<Eigen::VectorXd> xs = es.ask();
          std::vector<RolloutSample> batch(xs.size());
          for (std::size_t k = 0; k < xs.size(); ++k) {
            batch[k].cost = p.f(xs[k]);
            if (batch[k].cost < kTarget && reached < 0)
              reached = evaluations + static_cast<long>(xs.size());
          }
          evaluations += static_cast<long>(xs.size());
          es.tell(batch);
        }
        fmt::print("{},{},{},{}\n", p.name, n, seed, reached);
      }
    }
  }
  return 0;
}
