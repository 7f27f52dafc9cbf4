#include "inverted_double_pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

namespace {
double clip10(double v) {
  return std::clamp(v, -10.0, 10.0);
}
}  // namespace

ParamSchema InvertedDoublePendulum::schema() {
  ParamSchema s;
  s.string("model", "inverted_double_pendulum.xml",
           "MJCF file (a name without '/' is shipped beside the plugin)")
      .integer("frame_skip", 2, "MuJoCo steps (RK4, dt 0.01 s) per environment step")
      .range(1, 10000)
      .real("alive_bonus", 10.0, "reward per step before the distance and velocity penalties")
      .real("start_angle_range", 40.0, "reset: pole 1's angle ~ U(-range/2, range/2), degrees")
      .range(0.0, 360.0);
  return s;
}

std::shared_ptr<mjModel> InvertedDoublePendulum::load_model(const Params& p) {
  auto m = load_model_file(p);
  if (m->nq != 3 || m->nv != 3 || m->nu != 1)
    throw ParamError("model", "the double pendulum needs a slider, two hinges and one actuator");
  object_id(*m, mjOBJ_SITE, "tip", "model");
  return m;
}

InvertedDoublePendulum::InvertedDoublePendulum(const Params& p, const mjModel& m)
    : lane_(m),
      frame_skip_(static_cast<int>(p.integer("frame_skip"))),
      tip_(mj_name2id(&m, mjOBJ_SITE, "tip")),
      alive_bonus_(p.real("alive_bonus")),
      start_range_(p.real("start_angle_range") / 180.0 * std::numbers::pi),
      observation_space_(Box::unbounded(11)),
      action_space_(Box::symmetric(1, 1.0)) {
  lane_.settle();
}

void InvertedDoublePendulum::reset(Rng& rng, double* observation) {
  // rllab: qpos[1] = (rand - 0.5) * 40 deg, everything else at the model's rest.
  set_state(0.0, (rng.uniform() - 0.5) * start_range_, 0.0, observation);
}

void InvertedDoublePendulum::set_state(double x, double q1, double q2, double* observation) {
  lane_.restart();
  mjData& d = lane_.data();
  d.qpos[0] = x;
  d.qpos[1] = q1;
  d.qpos[2] = q2;
  lane_.settle();
  if (observation) observe(observation);
}

double InvertedDoublePendulum::tip_x() const {
  return lane_.data().site_xpos[3 * tip_];
}
double InvertedDoublePendulum::tip_y() const {
  return lane_.data().site_xpos[3 * tip_ + 2];
}

Transition InvertedDoublePendulum::step(const double* action, double* observation) {
  if (any_nan(action, 1)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  lane_.set_controls(action);
  const bool stable = lane_.advance(frame_skip_);
  lane_.settle();  // rllab calls model.forward(): tip and constraint forces of the new state
  observe(observation);
  const mjData& d = lane_.data();
  const double x = tip_x(), y = tip_y();
  const double v1 = d.qvel[1], v2 = d.qvel[2];
  const double reward =
      alive_bonus_ - (0.01 * x * x + (y - 2.0) * (y - 2.0)) - (1e-3 * v1 * v1 + 5e-3 * v2 * v2);
  return {reward, y <= 1.0 || !stable};
}

void InvertedDoublePendulum::observe(double* o) const {
  const mjData& d = lane_.data();
  o[0] = d.qpos[0];
  o[1] = std::sin(d.qpos[1]);
  o[2] = std::sin(d.qpos[2]);
  o[3] = std::cos(d.qpos[1]);
  o[4] = std::cos(d.qpos[2]);
  for (int i = 0; i < 3; ++i) o[5 + i] = clip10(d.qvel[i]);
  for (int i = 0; i < 3; ++i) o[8 + i] = clip10(d.qfrc_constraint[i]);
}

}  // namespace pois::mujoco_plugin
