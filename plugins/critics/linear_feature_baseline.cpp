#include "linear_feature_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ridge_regression.hpp"
#include "value_function_checks.hpp"

namespace pois::critics_plugin {

ParamSchema LinearFeatureBaseline::schema() {
  return ParamSchema()
      .real(
          "reg_coeff", 1e-5,
          "ridge regularisation of the first solve; x10 per retry, up to 5 solves, until finite (rllab 1e-5)")
      .greater_than(0.0)
      .real("clip", 10.0, "observations are clipped to [-clip, clip] before the features (rllab 10)")
      .greater_than(0.0)
      .real("time_scale", 100.0, "time features are powers of t / time_scale (rllab 100)")
      .greater_than(0.0);
}

LinearFeatureBaseline::LinearFeatureBaseline(const Params& params, const Context& context)
    : obs_dim_(static_cast<Eigen::Index>(context.observation_space.dim())),
      reg_coeff_(params.real("reg_coeff")),
      clip_(params.real("clip")),
      time_scale_(params.real("time_scale")) {
  if (obs_dim_ == 0) throw std::invalid_argument("linear-feature needs a non-empty observation space");
  coefficients_.setZero(feature_count());
  phi_.resize(feature_count());
}

void LinearFeatureBaseline::features(const double* observation, double time_step, double* phi) const {
  for (Eigen::Index i = 0; i < obs_dim_; ++i) {
    const double o = std::clamp(observation[i], -clip_, clip_);
    phi[i] = o;
    phi[obs_dim_ + i] = o * o;
  }
  const double u = time_step / time_scale_;
  double* tail = phi + 2 * obs_dim_;
  tail[0] = u;
  tail[1] = u * u;
  tail[2] = u * u * u;
  tail[3] = 1.0;
}

void LinearFeatureBaseline::begin_fit(Eigen::Index columns_total, Rng& /*rng*/) {
  check_fit_size("linear-feature", columns_total);
  fit_ = Fit::before_round;
}

bool LinearFeatureBaseline::next_round(FitRound& round) {
  if (fit_ == Fit::idle || fit_ == Fit::in_round)
    throw std::logic_error("linear-feature: next_round() outside a fit or before the round's finish_round()");
  if (fit_ == Fit::done) {
    fit_ = Fit::idle;
    return false;
  }
  round.over_all_columns(sum_size());
  fit_ = Fit::in_round;
  return true;
}

void LinearFeatureBaseline::add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                        const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                                        const Eigen::Ref<const Eigen::VectorXd>& targets,
                                        Eigen::Ref<Eigen::VectorXd> out) {
  if (fit_ != Fit::in_round) throw std::logic_error("linear-feature: add_partial() outside a round");
  check_partial_inputs("linear-feature", obs_dim_, observations, time_steps, targets, out, sum_size());
  const Eigen::Index t = observations.cols(), d = feature_count();
  if (design_.rows() != d || design_.cols() < t) design_.resize(d, t);
  // A Ref<const MatrixXd> has contiguous columns (inner stride 1).
  for (Eigen::Index k = 0; k < t; ++k)
    features(observations.col(k).data(), time_steps(k), design_.col(k).data());
  const auto f = design_.leftCols(t);
  normal_.resize(d, d);
  normal_.noalias() = f * f.transpose();
  Eigen::Index at = 0;
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index i = 0; i <= j; ++i) out(at++) += normal_(i, j);
  out.tail(d).noalias() += f * targets;
}

void LinearFeatureBaseline::finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) {
  if (fit_ != Fit::in_round) throw std::logic_error("linear-feature: finish_round() outside a round");
  fit_ = Fit::idle;  // a failed solve ends the fit; the previous coefficients stay
  check_sum_size("linear-feature", sum, sum_size());
  const Eigen::Index d = feature_count();
  normal_.resize(d, d);
  Eigen::Index at = 0;
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index i = 0; i <= j; ++i) normal_(i, j) = normal_(j, i) = sum(at++);
  rhs_ = sum.tail(d);
  RidgeSolution solution = solve_ridge(normal_, rhs_, reg_coeff_, attempts);
  last_regularisation_ = solution.regularisation;
  if (solution.coefficients.size() == 0)
    throw std::runtime_error("linear-feature: the ridge regression has no finite solution up to reg_coeff " +
                             format_real(solution.regularisation) + " (" + std::to_string(attempts) +
                             " attempts)");
  coefficients_ = std::move(solution.coefficients);
  fit_ = Fit::done;
}

void LinearFeatureBaseline::predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                    const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                                    Eigen::Ref<Eigen::VectorXd> values) {
  check_predict_inputs("linear-feature", obs_dim_, observations, time_steps, values);
  const Eigen::Index d = feature_count();
  for (Eigen::Index k = 0; k < observations.cols(); ++k) {
    features(observations.col(k).data(), time_steps(k), phi_.data());
    double v = 0.0;
    for (Eigen::Index j = 0; j < d; ++j) v += coefficients_(j) * phi_(j);
    values(k) = v;
  }
}

Eigen::VectorXd LinearFeatureBaseline::state() const {
  return coefficients_;
}

void LinearFeatureBaseline::restore(const Eigen::Ref<const Eigen::VectorXd>& state) {
  check_state_size("linear-feature", state, feature_count());
  coefficients_ = state;
}

}  // namespace pois::critics_plugin
