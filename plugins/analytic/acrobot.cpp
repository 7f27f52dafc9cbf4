#include "acrobot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pois::analytic_plugin {

namespace {
double wrap_angle(double x) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  return x - two_pi * std::floor((x + std::numbers::pi) / two_pi);
}
}  // namespace

ParamSchema Acrobot::schema() {
  return ParamSchema()
      .real("link_mass", 1.0, "mass of each link (kg)")
      .greater_than(0)
      .at_most(1e3)
      .real("link_length", 1.0, "length of each link (m)")
      .greater_than(0)
      .at_most(1e2)
      .real("link_com", 0.5, "distance from a link's joint to its centre of mass (m)")
      .greater_than(0)
      .at_most(1e2)
      .real("link_inertia", 1.0, "moment of inertia of each link about its centre of mass")
      .greater_than(0)
      .at_most(1e4)
      .real("gravity", 9.8, "gravitational acceleration (m/s^2)")
      .range(0, 100)
      .real("dt", 0.2, "RK4 step (s)")
      .range(0, 1, true, false)
      .real("torque_limit", 1.0, "torque for action 1; torque = torque_limit * clip(a, -1, 1)")
      .greater_than(0)
      .at_most(1e3);
}

Acrobot::Acrobot(const Params& p)
    : mass_(p.real("link_mass")),
      length_(p.real("link_length")),
      com_(p.real("link_com")),
      inertia_(p.real("link_inertia")),
      gravity_(p.real("gravity")),
      dt_(p.real("dt")),
      torque_limit_(p.real("torque_limit")),
      action_space_(Box::symmetric(1, 1.0)) {
  Eigen::VectorXd high(6);
  high << 1.0, 1.0, 1.0, 1.0, max_velocity_1, max_velocity_2;
  observation_space_ = {-high, high};
}

Acrobot::State Acrobot::derivative(const State& s, double torque) const {
  const double m = mass_, l1 = length_, lc = com_, I = inertia_, g = gravity_;
  const double th1 = s[0], th2 = s[1], dth1 = s[2], dth2 = s[3];
  const double d1 = m * lc * lc + m * (l1 * l1 + lc * lc + 2.0 * l1 * lc * std::cos(th2)) + 2.0 * I;
  const double d2 = m * (lc * lc + l1 * lc * std::cos(th2)) + I;
  // cos(x - pi/2) = sin(x)
  const double phi2 = m * lc * g * std::sin(th1 + th2);
  const double phi1 = -m * l1 * lc * dth2 * dth2 * std::sin(th2) -
                      2.0 * m * l1 * lc * dth2 * dth1 * std::sin(th2) +
                      (m * lc + m * l1) * g * std::sin(th1) + phi2;
  const double ddth2 = (torque + d2 / d1 * phi1 - m * l1 * lc * dth1 * dth1 * std::sin(th2) - phi2) /
                       (m * lc * lc + I - d2 * d2 / d1);
  const double ddth1 = -(d2 * ddth2 + phi1) / d1;
  return {dth1, dth2, ddth1, ddth2};
}

double Acrobot::energy(const State& s) const {
  const double m = mass_, l1 = length_, lc = com_, I = inertia_, g = gravity_;
  const double th1 = s[0], th2 = s[1], dth1 = s[2], dth2 = s[3];
  // Mass matrix [[d1, d2], [d2, d3]] of the equations of motion above.
  const double d1 = m * lc * lc + m * (l1 * l1 + lc * lc + 2.0 * l1 * lc * std::cos(th2)) + 2.0 * I;
  const double d2 = m * (lc * lc + l1 * lc * std::cos(th2)) + I;
  const double d3 = m * lc * lc + I;
  const double kinetic = 0.5 * d1 * dth1 * dth1 + d2 * dth1 * dth2 + 0.5 * d3 * dth2 * dth2;
  const double potential =
      -m * g * lc * std::cos(th1) - m * g * (l1 * std::cos(th1) + lc * std::cos(th1 + th2));
  return kinetic + potential;
}

void Acrobot::reset(Rng& rng, double* observation) {
  State s;
  for (double& v : s) v = rng.uniform(-0.1, 0.1);
  set_state(s, observation);
}

Transition Acrobot::step(const double* action, Rng& /*rng*/, double* observation) {
  const double torque = torque_limit_ * std::clamp(action[0], -1.0, 1.0);
  const State& s = state_;
  auto add = [](const State& a, const State& k, double h) {
    return State{a[0] + h * k[0], a[1] + h * k[1], a[2] + h * k[2], a[3] + h * k[3]};
  };
  const State k1 = derivative(s, torque);
  const State k2 = derivative(add(s, k1, 0.5 * dt_), torque);
  const State k3 = derivative(add(s, k2, 0.5 * dt_), torque);
  const State k4 = derivative(add(s, k3, dt_), torque);
  State n;
  for (int i = 0; i < 4; ++i) n[i] = s[i] + dt_ / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  n[0] = wrap_angle(n[0]);
  n[1] = wrap_angle(n[1]);
  n[2] = std::clamp(n[2], -max_velocity_1, max_velocity_1);
  n[3] = std::clamp(n[3], -max_velocity_2, max_velocity_2);
  state_ = n;
  write_observation(observation);
  const bool terminal = -std::cos(n[0]) - std::cos(n[0] + n[1]) > 1.0;
  return {terminal ? 0.0 : -1.0, terminal};
}

void Acrobot::set_state(const State& s, double* observation) {
  state_ = s;
  if (observation) write_observation(observation);
}

void Acrobot::write_observation(double* o) const {
  o[0] = std::cos(state_[0]);
  o[1] = std::sin(state_[0]);
  o[2] = std::cos(state_[1]);
  o[3] = std::sin(state_[1]);
  o[4] = state_[2];
  o[5] = state_[3];
}

}  // namespace pois::analytic_plugin

namespace pois::analytic_plugin {

void Acrobot::draw(Scene& scene) const {
  // th1 = 0 hangs straight down; the tip's height is -l cos th1 - l cos(th1 + th2).
  const double l = length_, th1 = state_[0], th2 = state_[1];
  const double x1 = l * std::sin(th1), y1 = -l * std::cos(th1);
  const double x2 = x1 + l * std::sin(th1 + th2), y2 = y1 - l * std::cos(th1 + th2);
  scene.window(-2.2 * l, 2.2 * l, -2.2 * l, 2.2 * l);
  scene.time_step = dt_;
  scene.hairline({-2.2 * l, l, 2.2 * l, l}, 0xc0392b, true);
  scene.label(-2.1 * l, 1.05 * l, "ends: tip height > 1", 0xc0392b);
  scene.bar({0.0, 0.0, x1, y1}, 0.05 * l, 0x4c78a8);
  scene.bar({x1, y1, x2, y2}, 0.05 * l, 0xf58518);
  scene.circle(0.0, 0.0, 0.04 * l, 0xffffff);
  scene.circle(x1, y1, 0.04 * l, 0xffffff);
}

}  // namespace pois::analytic_plugin
