#include "mjcf_model.hpp"

#include <algorithm>
#include <limits>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The body whose joints make the root: the first child of the world that has joints.
int root_body(const mjModel& m) {
  for (int b = 1; b < m.nbody; ++b)
    if (m.body_parentid[b] == 0 && m.body_jntnum[b] > 0) return b;
  return -1;
}

// qpos indices of the root's x and y: a free joint's first two, or slide joints of the
// root body along the world x or y axis.
std::vector<int> root_xy_positions(const mjModel& m) {
  std::vector<int> out;
  const int b = root_body(m);
  if (b < 0) return out;
  for (int j = m.body_jntadr[b]; j < m.body_jntadr[b] + m.body_jntnum[b]; ++j) {
    const int adr = m.jnt_qposadr[j];
    if (m.jnt_type[j] == mjJNT_FREE) {
      out.push_back(adr);
      out.push_back(adr + 1);
    } else if (m.jnt_type[j] == mjJNT_SLIDE) {
      const mjtNum* axis = m.jnt_axis + 3 * j;
      if (axis[2] == 0.0 && (axis[0] == 0.0 || axis[1] == 0.0)) out.push_back(adr);
    }
  }
  return out;
}

}  // namespace

ParamSchema MjcfModel::schema() {
  ParamSchema s;
  s.string("model", "", "MJCF file; a path (relative to the current directory) or a shipped model's name")
      .required()
      .integer("frame_skip", 1, "MuJoCo steps (the file's timestep) per environment step")
      .range(1, 10000)
      .boolean("exclude_root_xy", false,
               "leave the root's x and y (a free joint's, or the root body's slides along x and y) out of "
               "the observation")
      .string("forward_body", "", "body whose x velocity is rewarded (\"\": the root body)")
      .real("ctrl_cost", 0.0, "reward -= ctrl_cost * |a|^2 (a the policy's action clipped to [-1, 1])")
      .at_least(0.0)
      .real("alive_bonus", 0.0, "reward per step")
      .string("height_body", "",
              "body whose height (world z) ends the episode when it leaves height_range (\"\": never)")
      .real_list("height_range", {-inf, inf}, "[min, max] of height_body's z; outside it the episode ends")
      .allow_infinite()  // the default: no bounds
      .real("reset_noise_scale", 0.01, "reset: qpos0 + U(-s, s) and qvel U(-s, s) per coordinate")
      .at_least(0.0);
  return s;
}

std::shared_ptr<mjModel> MjcfModel::load_model(const Params& p) {
  auto m = load_model_file(p);
  if (m->nu == 0) throw ParamError("model", "the model has no actuators: nothing for a policy to act on");
  for (int i = 0; i < m->nu; ++i)
    if (!m->actuator_ctrllimited[i]) {
      const char* name = mj_id2name(m.get(), mjOBJ_ACTUATOR, i);
      throw ParamError("model",
                       "actuator " + (name ? std::string("\"") + name + "\"" : std::to_string(i)) +
                           " has no ctrlrange (ctrllimited=\"true\"): [-1, 1] cannot be mapped onto it");
    }
  if (p.real_list("height_range").size() != 2)
    throw ParamError("height_range", "needs two values [min, max]");
  if (!p.string("forward_body").empty())
    object_id(*m, mjOBJ_BODY, p.string("forward_body"), "forward_body");
  else if (root_body(*m) < 0)
    throw ParamError("model", "the model has no body with joints below the world");
  if (!p.string("height_body").empty()) object_id(*m, mjOBJ_BODY, p.string("height_body"), "height_body");
  return m;
}

MjcfModel::MjcfModel(const Params& p, const mjModel& m)
    : lane_(m),
      frame_skip_(static_cast<int>(p.integer("frame_skip"))),
      forward_body_(p.string("forward_body").empty()
                        ? root_body(m)
                        : mj_name2id(&m, mjOBJ_BODY, p.string("forward_body").c_str())),
      height_body_(
          p.string("height_body").empty() ? -1 : mj_name2id(&m, mjOBJ_BODY, p.string("height_body").c_str())),
      ctrl_cost_(p.real("ctrl_cost")),
      alive_bonus_(p.real("alive_bonus")),
      noise_(p.real("reset_noise_scale")),
      height_range_{p.real_list("height_range")[0], p.real_list("height_range")[1]} {
  std::vector<int> skipped;
  if (p.boolean("exclude_root_xy")) skipped = root_xy_positions(m);
  for (int i = 0; i < m.nq; ++i)
    if (std::find(skipped.begin(), skipped.end(), i) == skipped.end()) observed_positions_.push_back(i);
  observation_space_ = Box::unbounded(observed_positions_.size() + static_cast<std::size_t>(m.nv));
  action_space_ = Box::symmetric(static_cast<std::size_t>(m.nu), 1.0);
  lane_.settle();
  x_before_ = lane_.data().xpos[3 * forward_body_];
}

void MjcfModel::reset(Rng& rng, double* observation) {
  lane_.restart();
  const mjModel& m = lane_.model();
  mjData& d = lane_.data();
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i] + rng.uniform(-noise_, noise_);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] = rng.uniform(-noise_, noise_);
  lane_.settle();
  x_before_ = d.xpos[3 * forward_body_];
  observe(observation);
}

Transition MjcfModel::step(const double* action, double* observation) {
  const mjModel& m = lane_.model();
  mjData& d = lane_.data();
  if (any_nan(action, m.nu)) {
    observe(observation);
    return {std::numeric_limits<double>::quiet_NaN(), true};
  }
  lane_.set_controls(action);
  const bool stable = lane_.advance(frame_skip_);
  mj_kinematics(&m, &d);  // body positions of the new state (mj_step leaves the old ones)
  observe(observation);
  const double x = d.xpos[3 * forward_body_];
  const double velocity = (x - x_before_) / (m.opt.timestep * frame_skip_);
  x_before_ = x;
  double cost = 0.0;
  for (int i = 0; i < m.nu; ++i) {
    const double a = std::clamp(action[i], -1.0, 1.0);
    cost += a * a;
  }
  bool terminal = !stable;
  if (height_body_ >= 0) {
    const double z = d.xpos[3 * height_body_ + 2];
    terminal = terminal || !(height_range_[0] <= z && z <= height_range_[1]);
  }
  return {velocity - ctrl_cost_ * cost + alive_bonus_, terminal};
}

void MjcfModel::observe(double* o) const {
  const mjData& d = lane_.data();
  for (int i : observed_positions_) *o++ = d.qpos[i];
  for (int i = 0; i < lane_.model().nv; ++i) *o++ = d.qvel[i];
}

}  // namespace pois::mujoco_plugin
