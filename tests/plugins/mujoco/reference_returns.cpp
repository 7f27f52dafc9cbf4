// mujoco_reference_returns: the figures docs/environments.md quotes for the MuJoCo tasks.
//  1. Mean return over 100 episodes (H = 500) of a uniformly random action policy
//     (a_i ~ U[-1, 1], generators derived from seed 1) for every mujoco task and for
//     box2d/double-inverted-pendulum.
//  2. One fixed linear controller on mujoco/inverted-double-pendulum and
//     box2d/double-inverted-pendulum from the same start (q1 = 10 deg, at rest): an LQR
//     gain designed on the MuJoCo model linearised about upright (finite differences of
//     one environment step), applied to both as a = -K (x, sin q1, sin q2, xdot, q1dot, q2dot) / 500.
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "double_inverted_pendulum.hpp"
#include "inverted_double_pendulum.hpp"
#include "locomotion.hpp"
#include "mujoco_environment.hpp"
#include "pois/environment.hpp"
#include "swimmer.hpp"

namespace {

template <class Env>
double random_return(Env& env) {
  const std::size_t na = env.action_space().dim(), no = env.observation_space().dim();
  std::vector<double> obs(no), a(na);
  const std::uint8_t on = 1;
  double total = 0.0;
  for (std::uint64_t e = 0; e < 100; ++e) {
    pois::Rng rng = pois::Rng::derive(1, 0, e, pois::Rng::environment);
    pois::Rng act = pois::Rng::derive(1, 0, e, pois::Rng::policy);
    env.reset(0, rng, obs.data());
    for (int t = 0; t < 500; ++t) {
      for (double& ai : a) ai = act.uniform(-1.0, 1.0);
      double r = 0.0;
      std::uint8_t terminal = 0;
      env.step(a.data(), &on, &rng, obs.data(), &r, &terminal);
      total += r;
      if (terminal) break;
    }
  }
  return total / 100.0;
}

template <class T>
double mujoco_random_return() {
  pois::mujoco_plugin::MujocoEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  return random_return(env);
}

using State = Eigen::Matrix<double, 6, 1>;  // x, q1, q2, xdot, q1dot, q2dot

// One environment step of the MuJoCo pendulum from state s with action a.
State mujoco_step(pois::mujoco_plugin::InvertedDoublePendulum& p, const State& s, double a) {
  double obs[11];
  p.set_state(s[0], s[1], s[2], obs);
  mjData& d = p.lane().data();
  for (int i = 0; i < 3; ++i) d.qvel[i] = s[3 + i];
  mj_forward(&p.lane().model(), &d);
  p.step(&a, obs);
  State out;
  for (int i = 0; i < 3; ++i) out[i] = d.qpos[i], out[3 + i] = d.qvel[i];
  return out;
}

Eigen::Matrix<double, 1, 6> lqr_gain() {
  pois::mujoco_plugin::MujocoEnvironment<pois::mujoco_plugin::InvertedDoublePendulum> env(
      pois::Params::defaults(pois::mujoco_plugin::InvertedDoublePendulum::schema()), pois::Context{});
  auto& p = env.task(0);
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 1> B;
  const double h = 1e-6;
  const State zero = State::Zero();
  for (int j = 0; j < 6; ++j) {
    State plus = zero, minus = zero;
    plus[j] = h, minus[j] = -h;
    A.col(j) = (mujoco_step(p, plus, 0.0) - mujoco_step(p, minus, 0.0)) / (2 * h);
  }
  B = (mujoco_step(p, zero, h) - mujoco_step(p, zero, -h)) / (2 * h);  // per unit action (500 N)
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Identity();
  Q(1, 1) = Q(2, 2) = 100.0;
  const double R = 1.0;
  Eigen::Matrix<double, 6, 6> P = Q;
  Eigen::Matrix<double, 1, 6> K;
  for (int it = 0; it < 5000; ++it) {
    K = (B.transpose() * P * A) / (R + (B.transpose() * P * B)(0, 0));
    P = Q + A.transpose() * P * (A - B * K);
  }
  return K;  // action a = -K s (in [-1, 1] units)
}

}  // namespace

int main() {
  using namespace pois::mujoco_plugin;
  std::printf("random-policy return (100 episodes, H = 500, a ~ U[-1, 1]):\n");
  std::printf("  mujoco/swimmer                   %9.1f\n", mujoco_random_return<Swimmer>());
  std::printf("  mujoco/inverted-double-pendulum  %9.1f\n", mujoco_random_return<InvertedDoublePendulum>());
  std::printf("  mujoco/hopper                    %9.1f\n", mujoco_random_return<Hopper>());
  std::printf("  mujoco/walker2d                  %9.1f\n", mujoco_random_return<Walker2d>());
  std::printf("  mujoco/half-cheetah              %9.1f\n", mujoco_random_return<HalfCheetah>());
  std::printf("  mujoco/ant                       %9.1f\n", mujoco_random_return<Ant>());
  {
    pois::TaskEnvironment<pois::box2d_plugin::DoubleInvertedPendulum> box(
        pois::Params::defaults(pois::box2d_plugin::DoubleInvertedPendulum::schema()), pois::Context{});
    std::printf("  box2d/double-inverted-pendulum   %9.1f\n", random_return(box));
  }

  const Eigen::Matrix<double, 1, 6> K = lqr_gain();
  std::printf("\nfixed linear controller a = -K (x, sin q1, sin q2, xdot, q1dot, q2dot), K =");
  for (int i = 0; i < 6; ++i) std::printf(" %.4g", K[i]);
  std::printf("\nfrom q1 = 10 deg at rest; columns: step, then x, q1, q2 (deg), reward for MuJoCo | Box2D\n");
  MujocoEnvironment<InvertedDoublePendulum> mj(pois::Params::defaults(InvertedDoublePendulum::schema()),
                                               pois::Context{});
  pois::box2d_plugin::DoubleInvertedPendulum bx(
      pois::Params::defaults(pois::box2d_plugin::DoubleInvertedPendulum::schema()));
  const double q0 = 10.0 / 180.0 * std::numbers::pi, deg = 180.0 / std::numbers::pi;
  double om[11], ob[11];
  mj.task(0).set_state(0.0, q0, 0.0, om);
  pois::box2d_plugin::DoublePendulumState s0;
  s0.q1 = q0;
  bx.set_state(s0, ob);
  pois::Rng rng(1);
  double ret_m = 0, ret_b = 0;
  bool done_m = false, done_b = false;
  auto control = [&](const double* o) {
    const double u = -(K[0] * o[0] + K[1] * o[1] + K[2] * o[2] + K[3] * o[5] + K[4] * o[6] + K[5] * o[7]);
    return u;
  };
  for (int t = 1; t <= 500; ++t) {
    double am = control(om), ab = control(ob);
    pois::Transition tm{0, true}, tb{0, true};
    if (!done_m) tm = mj.task(0).step(&am, om), ret_m += tm.reward, done_m = tm.terminal;
    if (!done_b) tb = bx.step(&ab, rng, ob), ret_b += tb.reward, done_b = tb.terminal;
    if (t <= 5 || t % 50 == 0 || t == 10 || t == 25) {
      const mjData& d = mj.task(0).lane().data();
      const auto sb = bx.state();
      std::printf("  %3d  %8.4f %8.3f %8.3f %7.3f | %8.4f %8.3f %8.3f %7.3f\n", t, d.qpos[0], d.qpos[1] * deg,
                  d.qpos[2] * deg, tm.reward, sb.x, sb.q1 * deg, sb.q2 * deg, tb.reward);
    }
  }
  std::printf("return over 500 steps: MuJoCo %.1f%s | Box2D %.1f%s\n", ret_m, done_m ? " (terminated)" : "",
              ret_b, done_b ? " (terminated)" : "");
  return 0;
}
