#include "lqg.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pois::analytic_plugin {

namespace {
std::vector<double> per_dimension(const Params& p, const char* name, std::size_t n) {
  const std::vector<double>& v = p.real_list(name);
  if (v.size() == 1) return std::vector<double>(n, v[0]);
  if (v.size() == n) return v;
  throw ParamError(
      name, "needs 1 or dimension = " + std::to_string(n) + " values, got " + std::to_string(v.size()));
}

Eigen::MatrixXd diagonal(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).asDiagonal();
}
}  // namespace

ParamSchema Lqg::schema() {
  return ParamSchema()
      .integer("dimension", 1, "state dimension n = action dimension")
      .range(1, 1000)
      .real_list("a", {1.0}, "diagonal of A: one value (A = a I) or n values")
      .min_length(1)
      .range(-100, 100)
      .real_list("b", {1.0}, "diagonal of B: one value (B = b I) or n values")
      .min_length(1)
      .range(-100, 100)
      .real_list("q", {0.9}, "diagonal of the state cost Q: one value or n values")
      .min_length(1)
      .range(0, 1e6)
      .real_list("r", {0.9}, "diagonal of the action cost R: one value or n values")
      .min_length(1)
      .greater_than(0)
      .at_most(1e6)
      .real("noise_std", 0.0, "standard deviation of each process-noise component")
      .range(0, 1e3)
      .choice("init_distribution", "uniform", {"uniform", "gaussian"},
              "initial state components: U[-init_range, init_range] or N(0, init_range^2)")
      .real("init_range", 4.0, "half-width (uniform) or standard deviation (gaussian) of the initial state")
      .range(0, 1e3);
}

Lqg::Lqg(const Params& p)
    : noise_std_(p.real("noise_std")),
      init_range_(p.real("init_range")),
      gaussian_init_(p.string("init_distribution") == "gaussian") {
  const auto n = static_cast<std::size_t>(p.integer("dimension"));
  a_ = per_dimension(p, "a", n);
  b_ = per_dimension(p, "b", n);
  q_ = per_dimension(p, "q", n);
  r_ = per_dimension(p, "r", n);
  state_.assign(n, 0.0);
  observation_space_ = Box::unbounded(n);
  action_space_ = Box::unbounded(n);
}

void Lqg::reset(Rng& rng, double* observation) {
  for (double& s : state_)
    s = gaussian_init_ ? rng.normal(0.0, init_range_) : rng.uniform(-init_range_, init_range_);
  std::copy(state_.begin(), state_.end(), observation);
}

Transition Lqg::step(const double* action, Rng& rng, double* observation) {
  double cost = 0.0;
  const std::size_t n = state_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double s = state_[i], u = action[i];
    cost += q_[i] * s * s + r_[i] * u * u;
    double next = a_[i] * s + b_[i] * u;
    if (noise_std_ > 0.0) next += noise_std_ * rng.normal();
    state_[i] = next;
    observation[i] = next;
  }
  return {-cost, false};
}

LqgModel Lqg::model() const {
  const auto n = static_cast<Eigen::Index>(state_.size());
  LqgModel m;
  m.A = diagonal(a_);
  m.B = diagonal(b_);
  m.Q = diagonal(q_);
  m.R = diagonal(r_);
  m.W = Eigen::MatrixXd::Identity(n, n) * (noise_std_ * noise_std_);
  const double second_moment = gaussian_init_ ? init_range_ * init_range_ : init_range_ * init_range_ / 3.0;
  m.M0 = Eigen::MatrixXd::Identity(n, n) * second_moment;
  return m;
}

void Lqg::set_state(const std::vector<double>& s, double* observation) {
  if (s.size() != state_.size()) throw std::invalid_argument("lqg: set_state needs dimension() values");
  state_ = s;
  if (observation) std::copy(s.begin(), s.end(), observation);
}

}  // namespace pois::analytic_plugin

namespace pois::analytic_plugin {

void Lqg::draw(Scene& scene) const {
  const double x = state_.empty() ? 0.0 : state_[0], y = state_.size() > 1 ? state_[1] : 0.0;
  const double r = init_range_ > 0 ? (gaussian_init_ ? 2.0 * init_range_ : init_range_) : 1.0;
  scene.window(-1.25 * r, 1.25 * r, -1.25 * r, 1.25 * r);
  // The state may leave the window under an unstable gain: the window grows with it.
  scene.x_min = std::min(scene.x_min, x - 0.1 * r), scene.x_max = std::max(scene.x_max, x + 0.1 * r);
  scene.y_min = std::min(scene.y_min, y - 0.1 * r), scene.y_max = std::max(scene.y_max, y + 0.1 * r);
  scene.hairline({-r, -r, r, -r, r, r, -r, r, -r, -r}, 0xb0b0b0, true);
  scene.hairline({-0.08 * r, 0.0, 0.08 * r, 0.0}, 0xc0392b);
  scene.hairline({0.0, -0.08 * r, 0.0, 0.08 * r}, 0xc0392b);
  scene.label(0.1 * r, 0.1 * r, "target 0", 0xc0392b);
  scene.circle(x, y, 0.05 * r, 0x4c78a8);
  scene.label(x + 0.07 * r, y - 0.12 * r, state_.size() > 2 ? "s[0], s[1]" : "s", 0x4c78a8);
}

}  // namespace pois::analytic_plugin
