#pragma once
// Checks shared by the learners (internal to peglab_learners).

#include <string>
#include <string_view>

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

/// Appends a sentence to info.message.
void add_message(UpdateInfo& info, const std::string& sentence);

}  // namespace peglab::detail
