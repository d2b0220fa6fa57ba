#pragma once
// The seed report's comparative claims, checked on a suite's results: the one place that
// knows the seed's names (its task peg_insertion, its learners fd, reinforce and pi2, its
// policies dmp and linear_gaussian). It runs nothing and writes no table: it reads the
// learning, landscape and robustness studies' results and states each claim as a Finding
// with its test (docs/statistics.md: log-rank with censoring for rollouts to success,
// Mann-Whitney for costs, Fisher for arrows and pushes, sign tests against a learner that
// repeats one run; Holm over the engines), and compares each verdict between groups that
// learn one experiment at two physics steps. On whenever the suite has learning groups; a
// [seed_claims] table holds no keys. (The section-6 studies check their own claims.)

#include "peglab/study/study.hpp"

namespace peglab {

class SeedClaimsStudy final : public Study {
 public:
  static StudyEntry entry();
  explicit SeedClaimsStudy(const SuiteContext& context);
  void report(const ResultStore& store, ReportWriter& out) const override;

 private:
  const SuiteContext& context_;
};

}  // namespace peglab
