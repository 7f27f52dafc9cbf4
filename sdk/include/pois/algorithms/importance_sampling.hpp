// Importance-sampling estimators and the effective sample size (spec section 2), all
// computed from log-weights l_i = log p(x_i) - log q(x_i).
//
// Gradients are returned as per-sample coefficients c_i = d(quantity)/d l_i: the caller
// turns them into a parameter gradient as sum_i c_i grad l_i (one backward pass), which
// keeps these functions independent of what the weights depend on.
#pragma once

#include <Eigen/Core>
#include <string_view>
#include "pois/component.hpp"  // POIS_API

namespace pois::estimators {

enum class Estimator { importance_sampling, self_normalized };

// "is" or "sn"; throws std::invalid_argument otherwise.
POIS_API Estimator parse_estimator(std::string_view name);

// J_IS = (1/N) sum_i w_i f_i, computed as exp(LSE(l) - log N) sum_i wtilde_i f_i so that
// huge weights give inf, never inf * 0. coefficients (size N, may alias nothing):
// c_i = w_i f_i / N.
POIS_API double importance_sampling(const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                                    const Eigen::Ref<const Eigen::VectorXd>& values,
                                    Eigen::Ref<Eigen::VectorXd> coefficients);

// J_SN = sum_i wtilde_i f_i; c_i = wtilde_i (f_i - J_SN).
POIS_API double self_normalized(const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                                const Eigen::Ref<const Eigen::VectorXd>& values,
                                Eigen::Ref<Eigen::VectorXd> coefficients);

// Dispatches on `which`.
POIS_API double estimate(Estimator which, const Eigen::Ref<const Eigen::VectorXd>& log_weights,
                         const Eigen::Ref<const Eigen::VectorXd>& values,
                         Eigen::Ref<Eigen::VectorXd> coefficients);

// ESS = (sum w)^2 / sum w^2 = exp(2 LSE(l) - LSE(2 l)), in [1, N] for finite weights.
POIS_API double effective_sample_size(const Eigen::Ref<const Eigen::VectorXd>& log_weights);

// As above; coefficients c_i = dESS/dl_i = 2 ESS (wtilde_i - w_i^2 / sum_k w_k^2). The
// coefficients are *added* to `coefficients`, scaled by `scale`, so bounds can fold the
// ESS penalty into the estimator's coefficients in place.
POIS_API double effective_sample_size(const Eigen::Ref<const Eigen::VectorXd>& log_weights, double scale,
                                      Eigen::Ref<Eigen::VectorXd> coefficients);

}  // namespace pois::estimators
