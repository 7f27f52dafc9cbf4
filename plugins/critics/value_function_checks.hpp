// Argument checks shared by the critics: a wrong shape or a non-finite input is a clear
// std::invalid_argument naming the component, never a silent read out of bounds.
#pragma once

#include <Eigen/Core>
#include <string>

namespace pois::critics_plugin {

// begin_fit(): at least one column.
void check_fit_size(const std::string& who, Eigen::Index columns_total);
// add_partial(): matching shapes, at least one column, finite inputs, `out` of the round's size.
void check_partial_inputs(const std::string& who, Eigen::Index obs_dim,
                          const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                          const Eigen::Ref<const Eigen::VectorXd>& targets,
                          const Eigen::Ref<const Eigen::VectorXd>& out, Eigen::Index sum_size);
// finish_round(): a sum of the round's size.
void check_sum_size(const std::string& who, const Eigen::Ref<const Eigen::VectorXd>& sum,
                    Eigen::Index sum_size);
void check_predict_inputs(const std::string& who, Eigen::Index obs_dim,
                          const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                          const Eigen::Ref<const Eigen::VectorXd>& values);
void check_state_size(const std::string& who, const Eigen::Ref<const Eigen::VectorXd>& state,
                      Eigen::Index expected);

}  // namespace pois::critics_plugin
