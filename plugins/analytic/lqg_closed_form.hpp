// Closed forms of the linear-quadratic Gaussian regulator
//
//   s_{t+1} = A s_t + B a_t + w_t,  w_t ~ N(0, W),  E[s_0 s_0^T] = M0,
//   r_t = -(s_t^T Q s_t + a_t^T R a_t),
//
// the ground truth for tests of gradients, bounds and convergence.
//
// What is exact: lqg_expected_return() is E[sum_{t<H} gamma^t r_t] of the stationary
// linear Gaussian policy a_t = K s_t + e_t, e_t ~ N(0, Sigma), for a finite horizon H, in
// exact arithmetic up to rounding. It propagates the state second moment
//   M_{t+1} = (A + B K) M_t (A + B K)^T + B Sigma B^T + W
// and sums -gamma^t [tr(Q M_t) + tr(R (K M_t K^T + Sigma))]. Only E[s_0 s_0^T] enters,
// so it holds for any initial distribution with that second moment (any mean).
//
// What lqg_optimal_gain() optimises: the discounted INFINITE-horizon cost
// E[sum_{t>=0} gamma^t (s^T Q s + a^T R a)], over all policies, from every initial state;
// the optimum is the linear a = K* s, with K* from the stationary discounted Riccati
// equation, for any noise W and any Sigma (certainty equivalence). It is not the optimum of
// a finite horizon H (that is time-varying), only its limit: for gamma < 1 or a stable
// closed loop, the stationary K* is optimal among stationary gains up to terms that vanish
// as H grows.
#pragma once

#include <Eigen/Core>

namespace pois::analytic_plugin {

struct LqgModel {
  Eigen::MatrixXd A, B;  // n x n, n x m
  Eigen::MatrixXd Q, R;  // n x n positive semi-definite, m x m positive definite
  Eigen::MatrixXd W;     // process-noise covariance, n x n
  Eigen::MatrixXd M0;    // initial second moment E[s_0 s_0^T], n x n
};

// P solving P = Q + gamma A^T P A - gamma^2 A^T P B (R + gamma B^T P B)^{-1} B^T P A, by
// iterating the Riccati map from P = Q to a fixed point. Throws std::runtime_error when it
// does not converge (e.g. gamma = 1 and (A, B) not stabilisable), std::invalid_argument
// on inconsistent sizes or gamma outside (0, 1].
Eigen::MatrixXd lqg_riccati(const LqgModel& model, double gamma);

// K* = -gamma (R + gamma B^T P B)^{-1} B^T P A (m x n), so the optimal action is a = K* s.
Eigen::MatrixXd lqg_optimal_gain(const LqgModel& model, double gamma);

// E[sum_{t<horizon} gamma^t r_t] of a = K s + N(0, Sigma) (Sigma = 0: deterministic).
// gamma in [0, 1]; K is m x n, Sigma m x m. A closed loop that diverges until the second
// moment overflows gives -infinity (never NaN).
double lqg_expected_return(const LqgModel& model, const Eigen::MatrixXd& K, const Eigen::MatrixXd& Sigma,
                           int horizon, double gamma);

}  // namespace pois::analytic_plugin
