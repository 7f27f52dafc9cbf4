// A hand-written, single-file P-POIS on the classic cart-pole: no plugins, no framework,
// one thread, everything inlined. It is the performance baseline the framework is
// compared with, and a real algorithm (tests check that it learns).
//
// Task (environments.md "Analytic tasks"): m_cart 1.0, m_pole 0.1, half-length 0.5,
// g 9.8, explicit Euler in gym's update order, dt 0.02, force = 10 clip(a, -1, 1),
// reward 1 per step, terminal at |x| > 2.4 or |theta| > 12 deg, initial state uniform in
// [-0.05, 0.05]^4. Controller a = w.s + b (5 weights). Hyperpolicy N(mu, diag(sigma^2))
// over the 5 weights, rho = (mu, log sigma), mu0 = 0, sigma0 = 1.
//
// P-POIS (algorithms.md sections 2-8): self-normalised importance weights in log space,
// exact d2 between diagonal Gaussians, bound max-d2 (lambda = max|R| sqrt((1-delta)/delta),
// delta 0.4), natural gradient with the exact diagonal Fisher, parabolic line search,
// up to 100 offline iterations. Draws: pois::Rng::derive(seed, iteration, episode, stream).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "pois/rng.hpp"

namespace pois::handwritten {

inline constexpr int weights = 5;              // controller parameters (4 gains + bias)
inline constexpr int dimension = 2 * weights;  // rho = (mu, log sigma)
using Rho = std::array<double, dimension>;

// Classic cart-pole, gym's CartPoleEnv update with a continuous force.
struct CartPole {
  static constexpr double gravity = 9.8, mass_cart = 1.0, mass_pole = 0.1, half_length = 0.5;
  static constexpr double total_mass = mass_cart + mass_pole, pole_mass_length = mass_pole * half_length;
  static constexpr double dt = 0.02, force_scale = 10.0, x_limit = 2.4;
  static constexpr double theta_limit = 12.0 * 2.0 * 3.14159265358979323846 / 360.0;

  double x = 0.0, x_dot = 0.0, theta = 0.0, theta_dot = 0.0;

  void reset(Rng& rng) {
    x = rng.uniform(-0.05, 0.05);
    x_dot = rng.uniform(-0.05, 0.05);
    theta = rng.uniform(-0.05, 0.05);
    theta_dot = rng.uniform(-0.05, 0.05);
  }
  // Returns true when the new state is terminal.
  bool step(double action) {
    const double a = action < -1.0 ? -1.0 : (action > 1.0 ? 1.0 : action);
    const double force = force_scale * a;
    const double cos_t = std::cos(theta), sin_t = std::sin(theta);
    const double temp = (force + pole_mass_length * theta_dot * theta_dot * sin_t) / total_mass;
    const double theta_acc = (gravity * sin_t - cos_t * temp) /
                             (half_length * (4.0 / 3.0 - mass_pole * cos_t * cos_t / total_mass));
    const double x_acc = temp - pole_mass_length * theta_acc * cos_t / total_mass;
    x += dt * x_dot;
    x_dot += dt * x_acc;
    theta += dt * theta_dot;
    theta_dot += dt * theta_acc;
    return x < -x_limit || x > x_limit || theta < -theta_limit || theta > theta_limit;
  }
};

// One episode with the linear controller w; returns the undiscounted return, adds the
// steps taken to `steps`.
inline double rollout(const double* w, Rng& rng, int horizon, std::size_t& steps) {
  CartPole env;
  env.reset(rng);
  double ret = 0.0;
  for (int t = 0; t < horizon; ++t) {
    const double a = w[0] * env.x + w[1] * env.x_dot + w[2] * env.theta + w[3] * env.theta_dot + w[4];
    const bool done = env.step(a);
    ret += 1.0;
    ++steps;
    if (done) break;
  }
  return ret;
}

// The offline objective on one batch: L(rho') = J_SN(rho') - lambda sqrt(d2(rho'||rho)/N).
class Bound {
 public:
  Bound(std::size_t episodes, double delta)
      : delta_(delta),
        thetas_(episodes * weights),
        returns_(episodes),
        log_q_(episodes),
        log_w_(episodes),
        w_(episodes) {}

  // Behavioural parameters and the batch; thetas are stored episode-major (5 per episode).
  double* thetas() { return thetas_.data(); }
  double* returns() { return returns_.data(); }
  std::size_t episodes() const { return returns_.size(); }

  // Call after filling the batch at behavioural rho.
  void begin(const Rho& rho) {
    rho_ = rho;
    double m = 0.0;
    for (double r : returns_) m = std::max(m, std::abs(r));
    lambda_ = m * std::sqrt((1.0 - delta_) / delta_);
    for (std::size_t i = 0; i < returns_.size(); ++i) log_q_[i] = log_density(rho, &thetas_[i * weights]);
  }

  struct Value {
    double bound, estimate, d2;
  };

  // dJ/dx and dd2/dx, for tools that treat the divergence as a constraint.
  struct Parts {
    Rho estimate_gradient, divergence_gradient;
  };

  // Bound at x; when grad is non-null, also dL/dx (and the parts' gradients when `parts` is
  // non-null). A non-finite bound means d2 overflowed (the target more than sqrt(2) times
  // wider than the behaviour in some coordinate).
  Value evaluate(const Rho& x, Rho* grad, Parts* parts = nullptr) {
    const std::size_t n = returns_.size();
    std::array<double, weights> inv_sd{};
    for (int j = 0; j < weights; ++j) inv_sd[j] = std::exp(-x[weights + j]);
    // Log-weights: differences of log-densities (constants cancel).
    double max_l = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double l = log_density(x, &thetas_[i * weights], inv_sd) - log_q_[i];
      log_w_[i] = l;
      max_l = std::max(max_l, l);
    }
    double sum_w = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum_w += (w_[i] = std::exp(log_w_[i] - max_l));
    double estimate = 0.0;
    for (std::size_t i = 0; i < n; ++i) estimate += (w_[i] /= sum_w) * returns_[i];

    // Exact D2(nu_x || nu_rho), diagonal Gaussians.
    double d2_log = 0.0;
    std::array<double, weights> v{}, dmu{}, sp2{};
    bool finite = true;
    for (int j = 0; j < weights; ++j) {
      const double sq2 = std::exp(2.0 * rho_[weights + j]);
      sp2[j] = std::exp(2.0 * x[weights + j]);
      v[j] = 2.0 * sq2 - sp2[j];
      dmu[j] = x[j] - rho_[j];
      if (!(v[j] > 0.0)) {
        finite = false;
        break;
      }
      d2_log +=
          dmu[j] * dmu[j] / v[j] - 0.5 * (std::log(v[j]) + 2.0 * x[weights + j] - 4.0 * rho_[weights + j]);
    }
    const double inf = std::numeric_limits<double>::infinity();
    if (!finite) return {-inf, estimate, inf};
    const double d2 = std::exp(d2_log);
    const double root = std::sqrt(d2 / static_cast<double>(n));
    const Value out{estimate - lambda_ * root, estimate, d2};
    if (!grad) return out;

    // dJ_SN/dx = sum_i wt_i (R_i - J) dlog nu_x(theta_i)/dx.
    Rho& g = *grad;
    g.fill(0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double c = w_[i] * (returns_[i] - estimate);
      const double* th = &thetas_[i * weights];
      for (int j = 0; j < weights; ++j) {
        const double inv_var = inv_sd[j] * inv_sd[j];
        const double d = th[j] - x[j];
        g[j] += c * d * inv_var;
        g[weights + j] += c * (d * d * inv_var - 1.0);
      }
    }
    if (parts) parts->estimate_gradient = g;
    // d sqrt(d2/N)/dx = 1/2 sqrt(d2/N) dD2/dx.
    const double scale = lambda_ * 0.5 * root;
    for (int j = 0; j < weights; ++j) {
      const double dmean = 2.0 * dmu[j] / v[j];
      const double dlog_sd = 2.0 * sp2[j] * dmu[j] * dmu[j] / (v[j] * v[j]) + sp2[j] / v[j] - 1.0;
      g[j] -= scale * dmean;
      g[weights + j] -= scale * dlog_sd;
      if (parts) {
        parts->divergence_gradient[j] = d2 * dmean;
        parts->divergence_gradient[weights + j] = d2 * dlog_sd;
      }
    }
    return out;
  }

 private:
  // log nu_x(theta) up to the constant -weights/2 log(2 pi).
  static double log_density(const Rho& x, const double* th, const std::array<double, weights>& inv_sd) {
    double l = 0.0;
    for (int j = 0; j < weights; ++j) {
      const double z = (th[j] - x[j]) * inv_sd[j];
      l += -0.5 * z * z - x[weights + j];
    }
    return l;
  }
  static double log_density(const Rho& x, const double* th) {
    std::array<double, weights> inv_sd{};
    for (int j = 0; j < weights; ++j) inv_sd[j] = std::exp(-x[weights + j]);
    return log_density(x, th, inv_sd);
  }

  double delta_;
  double lambda_ = 0.0;
  Rho rho_{};
  std::vector<double> thetas_, returns_, log_q_, log_w_, w_;
};

// Parabolic line search (algorithms.md section 8, eta = 2) along n with slope b = g^T n.
// Returns the accepted step size alpha (0: stay), sets x to x0 + alpha n and value to L(x).
inline double parabolic_line_search(Bound& f, const Rho& x0, double value0, const Rho& n, double b, Rho& x,
                                    double& value, int& evaluations) {
  double eps = 1.0, prev = -std::numeric_limits<double>::infinity();
  double best_alpha = 0.0, best_value = value0;
  Rho trial;
  for (int l = 0; l < 30; ++l) {
    const double alpha = eps / b;
    for (int k = 0; k < dimension; ++k) trial[k] = x0[k] + alpha * n[k];
    const double v = f.evaluate(trial, nullptr).bound;
    ++evaluations;
    double gain = v - value0;
    if (!std::isfinite(gain)) gain = -std::numeric_limits<double>::infinity();  // roll back
    if (gain <= prev + 1e-4) break;
    prev = gain;
    best_alpha = alpha;
    best_value = v;
    if (gain > eps * 0.75)
      eps *= 2.0;
    else
      eps = eps * eps / (2.0 * (eps - gain));
  }
  if (prev < 0.0) {  // no improving step
    x = x0;
    value = value0;
    return 0.0;
  }
  for (int k = 0; k < dimension; ++k) x[k] = x0[k] + best_alpha * n[k];
  value = best_value;
  return best_alpha;
}

// Offline phase from x0 = rho on the current batch; returns the new rho.
inline Rho offline_phase(Bound& f, const Rho& rho, int max_iterations, int& evaluations) {
  Rho x = rho, g, n, next;
  Bound::Value at = f.evaluate(x, &g);
  ++evaluations;
  for (int it = 0; it < max_iterations; ++it) {
    bool finite = std::isfinite(at.bound);
    for (double gk : g) finite = finite && std::isfinite(gk);
    if (!finite) break;  // keep the last good point
    // Natural gradient with the exact Fisher at x: 1/sigma^2 for mu, 2 for log sigma.
    double slope = 0.0;
    for (int j = 0; j < weights; ++j) {
      n[j] = std::exp(2.0 * x[weights + j]) * g[j];
      n[weights + j] = 0.5 * g[weights + j];
    }
    for (int k = 0; k < dimension; ++k) slope += g[k] * n[k];
    if (!(std::sqrt(slope) >= 1e-4)) break;
    double value = 0.0;
    const double alpha = parabolic_line_search(f, x, at.bound, n, slope, next, value, evaluations);
    if (alpha == 0.0) break;
    const double improvement = value - at.bound;
    x = next;
    at = f.evaluate(x, &g);
    ++evaluations;
    if (improvement < 1e-4) break;
  }
  return x;
}

struct HandwrittenResult {
  std::vector<double> mean_returns;  // undiscounted mean return of each behavioural batch
  std::size_t timesteps = 0;
  double sampling_seconds = 0.0, total_seconds = 0.0;
  int evaluations = 0;  // bound evaluations over all offline phases
  Rho final_rho{};
};

inline HandwrittenResult run_handwritten_ppois(std::uint64_t seed, int iterations, std::size_t episodes,
                                               int horizon, double delta = 0.4,
                                               int max_offline_iterations = 100) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  HandwrittenResult result;
  result.mean_returns.reserve(static_cast<std::size_t>(iterations));
  Rho rho{};  // mu = 0, log sigma = 0
  Bound bound(episodes, delta);
  for (int it = 0; it < iterations; ++it) {
    const auto sampling_start = clock::now();
    double* thetas = bound.thetas();
    double* returns = bound.returns();
    double sum = 0.0;
    for (std::size_t i = 0; i < episodes; ++i) {
      const auto iter = static_cast<std::uint64_t>(it);
      Rng prng = Rng::derive(seed, iter, i, Rng::parameters);
      double* th = thetas + i * weights;
      for (int j = 0; j < weights; ++j) th[j] = rho[j] + std::exp(rho[weights + j]) * prng.normal();
      Rng erng = Rng::derive(seed, iter, i, Rng::environment);
      returns[i] = rollout(th, erng, horizon, result.timesteps);
      sum += returns[i];
    }
    result.sampling_seconds += std::chrono::duration<double>(clock::now() - sampling_start).count();
    result.mean_returns.push_back(sum / static_cast<double>(episodes));
    bound.begin(rho);
    rho = offline_phase(bound, rho, max_offline_iterations, result.evaluations);
  }
  result.final_rho = rho;
  result.total_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return result;
}

}  // namespace pois::handwritten
