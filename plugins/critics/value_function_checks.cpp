#include "value_function_checks.hpp"

#include <cmath>
#include <stdexcept>

namespace pois::critics_plugin {

namespace {

std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
}

void check_shapes(const std::string& who, const char* call, Eigen::Index obs_dim,
                  const Eigen::Ref<const Eigen::MatrixXd>& observations, Eigen::Index time_steps,
                  Eigen::Index third, const char* third_name) {
  if (observations.rows() != obs_dim || time_steps != observations.cols() || third != observations.cols())
    throw std::invalid_argument(who + ": " + call + "() expects observations " + std::to_string(obs_dim) +
                                " x T with T time steps and T " + third_name + ", got observations " +
                                shape(observations) + ", " + std::to_string(time_steps) + " time steps and " +
                                std::to_string(third) + " " + third_name);
}

}  // namespace

void check_fit_size(const std::string& who, Eigen::Index columns_total) {
  if (columns_total < 1)
    throw std::invalid_argument(who + ": begin_fit() needs at least one sample, got " +
                                std::to_string(columns_total) + " columns");
}

void check_partial_inputs(const std::string& who, Eigen::Index obs_dim,
                          const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                          const Eigen::Ref<const Eigen::VectorXd>& targets,
                          const Eigen::Ref<const Eigen::VectorXd>& out, Eigen::Index sum_size) {
  check_shapes(who, "add_partial", obs_dim, observations, time_steps.size(), targets.size(), "targets");
  if (observations.cols() == 0)
    throw std::invalid_argument(who + ": add_partial() needs at least one sample");
  if (out.size() != sum_size)
    throw std::invalid_argument(who + ": add_partial() expects a partial sum of " + std::to_string(sum_size) +
                                " entries, got " + std::to_string(out.size()));
  for (Eigen::Index k = 0; k < observations.cols(); ++k)
    if (!observations.col(k).allFinite() || !std::isfinite(time_steps(k)) || !std::isfinite(targets(k)))
      throw std::invalid_argument(
          who + ": add_partial() got a non-finite observation, time step or target in column " +
          std::to_string(k) + " of its block");
}

void check_sum_size(const std::string& who, const Eigen::Ref<const Eigen::VectorXd>& sum,
                    Eigen::Index sum_size) {
  if (sum.size() != sum_size)
    throw std::invalid_argument(who + ": finish_round() expects a sum of " + std::to_string(sum_size) +
                                " entries, got " + std::to_string(sum.size()));
}

void check_predict_inputs(const std::string& who, Eigen::Index obs_dim,
                          const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                          const Eigen::Ref<const Eigen::VectorXd>& values) {
  check_shapes(who, "predict", obs_dim, observations, time_steps.size(), values.size(), "values");
}

void check_state_size(const std::string& who, const Eigen::Ref<const Eigen::VectorXd>& state,
                      Eigen::Index expected) {
  if (state.size() != expected)
    throw std::invalid_argument(who + ": restore() expects a state of " + std::to_string(expected) +
                                " numbers (as state() returns for this configuration), got " +
                                std::to_string(state.size()));
}

}  // namespace pois::critics_plugin
