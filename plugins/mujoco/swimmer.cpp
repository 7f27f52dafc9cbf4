#include "swimmer.hpp"

#include <limits>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

ParamSchema Swimmer::schema() {
  ParamSchema s;
  s.string("model", "swimmer.xml", "MJCF file (a name without '/' is shipped beside the plugin)")
      .integer("frame_skip", 50, "MuJoCo steps (dt 0.001 s) per environment step")
      .range(1, 10000)
      .real("ctrl_cost_coeff", 1e-2, "rllab's ctrl_cost_coeff: reward -= 0.5 coeff sum (ctrl / ctrl_limit)^2")
      .at_least(0.0)
      .real("reset_qpos_std", 0.01, "reset: qpos = qpos0 + N(0, std^2) per coordinate")
      .at_least(0.0)
      .real("reset_qvel_std", 0.1, "reset: qvel = N(0, std^2) per coordinate")
      .at_least(0.0);
  return s;
}

std::shared_ptr<mjModel> Swimmer::load_model(const Params& p) {
  auto m = load_model_file(p);
  if (m->nq != 5 || m->nv != 5 || m->nu != 2)
    throw ParamError("model",
                     "the swimmer needs 5 position coordinates and 2 actuators (rllab's swimmer.xml)");
  object_id(*m, mjOBJ_BODY, "torso", "model");
  return m;
}

Swimmer::Swimmer(const Params& p, const mjModel& m)
    : lane_(m),
      frame_skip_(static_cast<int>(p.integer("frame_skip"))),
      torso_(mj_name2id(&m, mjOBJ_BODY, "torso")),
      ctrl_cost_(0.5 * p.real("ctrl_cost_coeff")),
      qpos_noise_(p.real("reset_qpos_std")),
      qvel_noise_(p.real("reset_qvel_std")),
      observation_space_(Box::unbounded(13)),
      action_space_(Box::symmetric(2, 1.0)) {
  lane_.settle();
}

void Swimmer::reset(Rng& rng, double* observation) {
  // rllab's MujocoEnv.reset_mujoco: qpos0 + 0.01 N(0, 1), then qvel 0.1 N(0, 1).
  lane_.restart();
  const mjModel& m = lane_.model();
  mjData& d = lane_.data();
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i] + qpos_noise_ * rng.normal();
  for (int i = 0; i < m.nv; ++i) d.qvel[i] = qvel_noise_ * rng.normal();
  lane_.settle();
  observe(observation);
}

double Swimmer::forward_velocity() {
  mj_subtreeVel(&lane_.model(), &lane_.data());
  return lane_.data().subtree_linvel[3 * torso_];
}

Transition Swimmer::step(const double* action, double* observation) {
  const mjModel& m = lane_.model();
  if (any_nan(action, m.nu)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  lane_.set_controls(action);
  const bool stable = lane_.advance(frame_skip_);
  lane_.settle();  // rllab calls model.forward() after stepping: COM of the new state
  observe(observation);
  const mjData& d = lane_.data();
  double cost = 0.0;
  for (int i = 0; i < m.nu; ++i) {
    const double scaling = 0.5 * (m.actuator_ctrlrange[2 * i + 1] - m.actuator_ctrlrange[2 * i]);
    const double u = d.ctrl[i] / scaling;
    cost += u * u;
  }
  return {forward_velocity() - ctrl_cost_ * cost, !stable};
}

void Swimmer::observe(double* o) const {
  const mjModel& m = lane_.model();
  const mjData& d = lane_.data();
  for (int i = 0; i < m.nq; ++i) *o++ = d.qpos[i];
  for (int i = 0; i < m.nv; ++i) *o++ = d.qvel[i];
  for (int i = 0; i < 3; ++i) *o++ = d.subtree_com[3 * torso_ + i];
}

}  // namespace pois::mujoco_plugin
