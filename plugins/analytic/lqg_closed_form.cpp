#include "lqg_closed_form.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pois::analytic_plugin {

namespace {
void check_model(const LqgModel& m) {
  const auto n = m.A.rows(), k = m.B.cols();
  if (m.A.cols() != n || m.B.rows() != n || m.Q.rows() != n || m.Q.cols() != n || m.R.rows() != k ||
      m.R.cols() != k || m.W.rows() != n || m.W.cols() != n || m.M0.rows() != n || m.M0.cols() != n)
    throw std::invalid_argument("LqgModel: inconsistent matrix sizes");
}
}  // namespace

Eigen::MatrixXd lqg_riccati(const LqgModel& m, double gamma) {
  check_model(m);
  if (!(gamma > 0.0 && gamma <= 1.0)) throw std::invalid_argument("lqg_riccati: gamma must be in (0, 1]");
  Eigen::MatrixXd P = m.Q;
  constexpr int max_iterations = 1000000;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::MatrixXd BtPA = m.B.transpose() * P * m.A;
    const Eigen::MatrixXd S = m.R + gamma * m.B.transpose() * P * m.B;
    Eigen::MatrixXd next =
        m.Q + gamma * m.A.transpose() * P * m.A - gamma * gamma * BtPA.transpose() * S.ldlt().solve(BtPA);
    next = 0.5 * (next + next.transpose());
    if (!next.allFinite()) break;
    // Max-abs norms: a diverging P must not make both sides of the test infinite.
    const double change = (next - P).lpNorm<Eigen::Infinity>();
    P.swap(next);
    if (change <= 1e-14 * (1.0 + P.lpNorm<Eigen::Infinity>())) return P;
  }
  throw std::runtime_error("lqg_riccati: the Riccati iteration did not converge (is (A, B) stabilisable?)");
}

Eigen::MatrixXd lqg_optimal_gain(const LqgModel& m, double gamma) {
  const Eigen::MatrixXd P = lqg_riccati(m, gamma);
  const Eigen::MatrixXd S = m.R + gamma * m.B.transpose() * P * m.B;
  return -gamma * S.ldlt().solve(m.B.transpose() * P * m.A);
}

double lqg_expected_return(const LqgModel& m, const Eigen::MatrixXd& K, const Eigen::MatrixXd& Sigma,
                           int horizon, double gamma) {
  check_model(m);
  const auto n = m.A.rows(), k = m.B.cols();
  if (K.rows() != k || K.cols() != n || Sigma.rows() != k || Sigma.cols() != k)
    throw std::invalid_argument("lqg_expected_return: K must be m x n and Sigma m x m");
  if (horizon < 0 || !(gamma >= 0.0 && gamma <= 1.0))
    throw std::invalid_argument("lqg_expected_return: needs horizon >= 0 and gamma in [0, 1]");
  const Eigen::MatrixXd F = m.A + m.B * K;
  const Eigen::MatrixXd injected = m.B * Sigma * m.B.transpose() + m.W;
  const double action_noise_cost = (m.R * Sigma).trace();
  Eigen::MatrixXd M = m.M0;
  double total = 0.0, discount = 1.0;
  for (int t = 0; t < horizon; ++t) {
    const double cost = (m.Q * M).trace() + (m.R * K * M * K.transpose()).trace() + action_noise_cost;
    // Costs are traces of PSD products, so a non-finite one is overflow of a diverging
    // closed loop: the return is -inf, never NaN.
    if (!std::isfinite(cost)) return -std::numeric_limits<double>::infinity();
    total -= discount * cost;
    discount *= gamma;
    M = F * M * F.transpose() + injected;
  }
  return total;
}

}  // namespace pois::analytic_plugin
