#pragma once
// Checks shared by the learners (internal to peglab_learners).

#include <string>
#include <string_view>
#include <vector>

#include "peglab/learners/learner.hpp"

namespace peglab::detail {

/// Throws InputError unless theta is non-empty (or, with expected_size >= 0, of that size)
/// and finite.
void check_parameters(std::string_view learner, const Eigen::VectorXd& theta,
                      Eigen::Index expected_size = -1);

/// Throws RunError unless the batch has `expected` samples.
void check_batch_size(std::string_view learner, std::size_t got, std::size_t expected);

/// Adds update to theta if update and the result are finite; fills info.updated,
/// info.update and, on refusal, info.message. Never lets a NaN or infinity into theta.
void apply_update(Eigen::VectorXd& theta, const Eigen::VectorXd& update, UpdateInfo& info);

/// The step a gradient learner takes: step itself, or, when max_step > 0 and the step is
/// longer (Euclidean norm), step shortened to max_step with its direction kept (noted in
/// info.message). max_step = 0 is eq. 21 as written.
Eigen::VectorXd bounded_step(const Eigen::VectorXd& step, double max_step, UpdateInfo& info);

/// Throws InputError unless max_step is finite and >= 0.
void check_max_step(std::string_view learner, double max_step);

/// Appends a sentence to info.message.
void add_message(UpdateInfo& info, const std::string& sentence);

/// After a learner has sorted its batch into kept and excluded samples: sets info.used,
/// notes the excluded ones, and sets info.mean_cost from the kept samples' cost sum.
/// False when no sample was kept (info then says there is no update).
bool summarise_kept(UpdateInfo& info, std::size_t kept, std::size_t batch, double cost_sum);

/// The Gaussian searches' exploration (GaussianSearch, Cmaes): count standard normal
/// vectors of size n from the learner's stream for this iteration,
/// RandomStream({key.seed, key.run, key.iteration + iteration, key.rollout}), drawn vector by
/// vector, component by component.
std::vector<Eigen::VectorXd> standard_normal_batch(const StreamKey& key, int iteration, int count,
                                                   Eigen::Index n);

/// Indices 0..size-1 ordered by increasing cost; ties keep index order (deterministic).
std::vector<Eigen::Index> rank_by_cost(const Eigen::VectorXd& costs);

}  // namespace peglab::detail
