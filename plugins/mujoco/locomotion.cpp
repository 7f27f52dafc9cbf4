#include "locomotion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Defaults {
  const char* model;
  int frame_skip, nq, nu;
  double ctrl_cost, noise, velocity_clip;
  bool planar;  // root x, z, pitch (else a free joint)
};

Defaults defaults(Locomotion::Kind k) {
  switch (k) {
    case Locomotion::Kind::hopper:
      return {"hopper.xml", 4, 6, 3, 1e-3, 5e-3, 10.0, true};
    case Locomotion::Kind::walker2d:
      return {"walker2d.xml", 4, 9, 6, 1e-3, 5e-3, 10.0, true};
    case Locomotion::Kind::half_cheetah:
      return {"half_cheetah.xml", 5, 9, 6, 0.1, 0.1, inf, true};
    case Locomotion::Kind::ant:
      return {"ant.xml", 5, 15, 8, 0.5, 0.1, inf, false};
  }
  return {};
}

bool inside_open(double v, const std::array<double, 2>& r) {
  return r[0] < v && v < r[1];
}

}  // namespace

ParamSchema Locomotion::schema(Kind k) {
  const Defaults d = defaults(k);
  ParamSchema s;
  s.string("model", d.model, "MJCF file (a name without '/' is shipped beside the plugin)")
      .integer("frame_skip", d.frame_skip, "MuJoCo steps per environment step")
      .range(1, 10000)
      .real("forward_reward_weight", 1.0, "weight of the root's x velocity in the reward")
      .real("ctrl_cost_weight", d.ctrl_cost, "reward -= weight * |ctrl|^2")
      .at_least(0.0)
      .real("reset_noise_scale", d.noise,
            k == Kind::hopper || k == Kind::walker2d
                ? "reset: qpos0 + U(-s, s) and qvel + U(-s, s) per coordinate"
                : "reset: qpos0 + U(-s, s) per coordinate and qvel = s N(0, 1)")
      .at_least(0.0)
      .boolean("exclude_current_positions_from_observation", true,
               k == Kind::ant ? "leave the root's x and y out of the observation"
                              : "leave the root's x out of the observation");
  if (k == Kind::hopper || k == Kind::walker2d)
    s.real("velocity_clip", d.velocity_clip, "observed qvel clipped to +-clip").greater_than(0.0);
  if (k != Kind::half_cheetah) {
    s.real("healthy_reward", 1.0, "reward per step while healthy (or always, when unhealthy steps end it)")
        .boolean("terminate_when_unhealthy", true, "an unhealthy state ends the episode");
    if (k == Kind::hopper)
      s.real_list("healthy_z_range", {0.7, inf}, "healthy while min < torso z (qpos[1]) < max")
          .allow_infinite()  // no upper bound, as gym's
          .real_list("healthy_angle_range", {-0.2, 0.2},
                     "healthy while min < torso pitch (qpos[2]) < max (rad)")
          .real_list("healthy_state_range", {-100.0, 100.0},
                     "healthy while min < every qpos[2:], qvel < max");
    else if (k == Kind::walker2d)
      s.real_list("healthy_z_range", {0.8, 2.0}, "healthy while min < torso z (qpos[1]) < max")
          .real_list("healthy_angle_range", {-1.0, 1.0},
                     "healthy while min < torso pitch (qpos[2]) < max (rad)");
    else
      s.real_list("healthy_z_range", {0.2, 1.0},
                  "healthy while the state is finite and min <= torso z (qpos[2]) <= max");
  }
  return s;
}

std::shared_ptr<mjModel> Locomotion::load_model(Kind k, const Params& p) {
  const Defaults d = defaults(k);
  auto m = load_model_file(p);
  if (m->nq != d.nq || m->nu != d.nu)
    throw ParamError("model", std::string("this task needs ") + std::to_string(d.nq) +
                                  " position coordinates and " + std::to_string(d.nu) +
                                  " actuators, as gym's " + d.model);
  for (const char* range : {"healthy_z_range", "healthy_angle_range", "healthy_state_range"})
    if (p.contains(range) && p.real_list(range).size() != 2)
      throw ParamError(range, "needs two values [min, max]");
  return m;
}

Locomotion::Locomotion(Kind k, const Params& p, const mjModel& m)
    : kind_(k),
      lane_(m),
      frame_skip_(static_cast<int>(p.integer("frame_skip"))),
      skipped_positions_(p.boolean("exclude_current_positions_from_observation") ? (k == Kind::ant ? 2 : 1)
                                                                                 : 0),
      forward_weight_(p.real("forward_reward_weight")),
      ctrl_weight_(p.real("ctrl_cost_weight")),
      healthy_reward_(p.contains("healthy_reward") ? p.real("healthy_reward") : 0.0),
      noise_(p.real("reset_noise_scale")),
      velocity_clip_(p.contains("velocity_clip") ? p.real("velocity_clip") : inf),
      terminate_when_unhealthy_(p.contains("terminate_when_unhealthy") &&
                                p.boolean("terminate_when_unhealthy")),
      observation_space_(Box::unbounded(static_cast<std::size_t>(m.nq - skipped_positions_ + m.nv))),
      action_space_(Box::symmetric(static_cast<std::size_t>(m.nu), 1.0)) {
  auto range = [&](const char* name, std::array<double, 2>& out) {
    if (!p.contains(name)) return;
    const auto& v = p.real_list(name);
    out = {v[0], v[1]};
  };
  range("healthy_z_range", z_range_);
  range("healthy_angle_range", angle_range_);
  range("healthy_state_range", state_range_);
  lane_.settle();
}

void Locomotion::reset(Rng& rng, double* observation) {
  lane_.restart();
  const mjModel& m = lane_.model();
  mjData& d = lane_.data();
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i] + rng.uniform(-noise_, noise_);
  const bool uniform_velocity = kind_ == Kind::hopper || kind_ == Kind::walker2d;
  for (int i = 0; i < m.nv; ++i)
    d.qvel[i] = uniform_velocity ? rng.uniform(-noise_, noise_) : noise_ * rng.normal();
  // A free joint's quaternion stays as perturbed (gym does not normalise it; MuJoCo does
  // when it integrates).
  lane_.settle();
  observe(observation);
}

bool Locomotion::healthy() const {
  const mjModel& m = lane_.model();
  const mjData& d = lane_.data();
  switch (kind_) {
    case Kind::hopper: {
      for (int i = 2; i < m.nq; ++i)
        if (!inside_open(d.qpos[i], state_range_)) return false;
      for (int i = 0; i < m.nv; ++i)
        if (!inside_open(d.qvel[i], state_range_)) return false;
      return inside_open(d.qpos[1], z_range_) && inside_open(d.qpos[2], angle_range_);
    }
    case Kind::walker2d:
      return inside_open(d.qpos[1], z_range_) && inside_open(d.qpos[2], angle_range_);
    case Kind::ant: {
      for (int i = 0; i < m.nq; ++i)
        if (!std::isfinite(d.qpos[i])) return false;
      for (int i = 0; i < m.nv; ++i)
        if (!std::isfinite(d.qvel[i])) return false;
      return z_range_[0] <= d.qpos[2] && d.qpos[2] <= z_range_[1];
    }
    case Kind::half_cheetah:
      return true;
  }
  return true;
}

Transition Locomotion::step(const double* action, double* observation) {
  const mjModel& m = lane_.model();
  mjData& d = lane_.data();
  if (any_nan(action, m.nu)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  const double x_before = d.qpos[0];
  lane_.set_controls(action);
  const bool stable = lane_.advance(frame_skip_);
  observe(observation);
  const double x_velocity = (d.qpos[0] - x_before) / (m.opt.timestep * frame_skip_);
  double ctrl_cost = 0.0;
  for (int i = 0; i < m.nu; ++i) ctrl_cost += d.ctrl[i] * d.ctrl[i];
  const bool is_healthy = healthy();
  const double alive = (is_healthy || terminate_when_unhealthy_) ? healthy_reward_ : 0.0;
  const double reward = forward_weight_ * x_velocity + alive - ctrl_weight_ * ctrl_cost;
  return {reward, !stable || (terminate_when_unhealthy_ && !is_healthy)};
}

void Locomotion::observe(double* o) const {
  const mjModel& m = lane_.model();
  const mjData& d = lane_.data();
  for (int i = skipped_positions_; i < m.nq; ++i) *o++ = d.qpos[i];
  for (int i = 0; i < m.nv; ++i) *o++ = std::clamp(d.qvel[i], -velocity_clip_, velocity_clip_);
}

}  // namespace pois::mujoco_plugin
