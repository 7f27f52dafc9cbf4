// Each episode the sampler collects is the episode a plain single-instance rollout
// produces from Rng::derive(seed, iteration, episode, stream): the environment stream for
// reset and steps, the policy stream for actions, the parameters stream for a P-POIS
// episode's theta. Checked on several threads and lanes, so any mix-up of episodes,
// lanes or streams shows.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <pois/environment.hpp>
#include <pois/gaussian.hpp>
#include <pois/rng.hpp>
#include <vector>

#include "cartpole_classic.hpp"
#include "diagonal_gaussian.hpp"
#include "linear_controller.hpp"
#include "linear_policy.hpp"
#include "lqg.hpp"
#include "sampling/actor.hpp"
#include "sampling/sampler.hpp"

namespace {

using pois::Rng;

struct Episode {
  std::vector<double> rewards;
  Eigen::MatrixXd observations, actions;
  Eigen::VectorXd theta;
  double discounted = 0.0, undiscounted = 0.0;
  bool terminated = false;
};

pois::Params lqg_params() {
  pois::Params p = pois::Params::defaults(pois::analytic_plugin::Lqg::schema());
  p.set("dimension", std::int64_t{2});
  p.set("noise_std", 0.3);  // the environment stream matters in steps too
  return p;
}

pois::Context spaces(const pois::Box& obs, const pois::Box& act) {
  pois::Context c;
  c.observation_space = obs;
  c.action_space = act;
  return c;
}

// A-POIS: a_t ~ pi_theta(.|s_t) on a single task instance.
template <class TaskT>
Episode act_rollout(const pois::Params& task_params, pois::gaussian_plugin::LinearPolicy& policy,
                    const Eigen::VectorXd& theta, std::uint64_t seed, std::uint64_t iteration,
                    std::uint64_t episode, std::size_t horizon, double gamma) {
  TaskT task(task_params);
  const auto no = static_cast<Eigen::Index>(task.observation_space().dim());
  const auto na = static_cast<Eigen::Index>(task.action_space().dim());
  Rng env = Rng::derive(seed, iteration, episode, Rng::environment);
  Rng pol = Rng::derive(seed, iteration, episode, Rng::policy);
  Eigen::VectorXd obs(no), action(na);
  Eigen::MatrixXd dist(2 * na, 1);
  task.reset(env, obs.data());
  Episode e;
  e.observations.resize(no, 0);
  e.actions.resize(na, 0);
  double discount = 1.0;
  for (std::size_t t = 0; t < horizon; ++t) {
    e.observations.conservativeResize(no, e.observations.cols() + 1);
    e.observations.rightCols(1) = obs;
    policy.forward(theta, obs, dist);
    pois::gaussian::sample(dist.data(), na, pol, action.data());
    e.actions.conservativeResize(na, e.actions.cols() + 1);
    e.actions.rightCols(1) = action;
    const pois::Transition tr = task.step(action.data(), env, obs.data());
    e.rewards.push_back(tr.reward);
    e.discounted += discount * tr.reward;
    e.undiscounted += tr.reward;
    discount *= gamma;
    if (tr.terminal) {
      e.terminated = true;
      break;
    }
  }
  return e;
}

// P-POIS: theta ~ nu_rho once, then a_t = u_theta(s_t).
Episode controller_rollout(const pois::Params& task_params,
                           pois::gaussian_plugin::LinearController& controller,
                           const pois::gaussian_plugin::DiagonalGaussian& hyperpolicy,
                           const Eigen::VectorXd& rho, std::uint64_t seed, std::uint64_t iteration,
                           std::uint64_t episode, std::size_t horizon) {
  pois::analytic_plugin::CartPoleClassic task(task_params);
  Rng env = Rng::derive(seed, iteration, episode, Rng::environment);
  Rng par = Rng::derive(seed, iteration, episode, Rng::parameters);
  Episode e;
  e.theta.resize(static_cast<Eigen::Index>(controller.parameter_count()));
  hyperpolicy.sample(rho, par, e.theta);
  Eigen::VectorXd obs(4), action(1);
  task.reset(env, obs.data());
  for (std::size_t t = 0; t < horizon; ++t) {
    controller.act(e.theta, obs, action);
    const pois::Transition tr = task.step(action.data(), env, obs.data());
    e.rewards.push_back(tr.reward);
    e.discounted += tr.reward;
    e.undiscounted += tr.reward;
    if (tr.terminal) {
      e.terminated = true;
      break;
    }
  }
  return e;
}

void expect_episode(const pois::Batch& b, std::size_t i, const Episode& e, bool steps) {
  SCOPED_TRACE("episode " + std::to_string(i));
  ASSERT_EQ(b.length(i), e.rewards.size());
  EXPECT_EQ(b.returns(static_cast<Eigen::Index>(i)), e.discounted);
  EXPECT_EQ(b.undiscounted_returns(static_cast<Eigen::Index>(i)), e.undiscounted);
  EXPECT_EQ(b.terminated[i] != 0, e.terminated);
  if (steps) {
    const auto lo = static_cast<Eigen::Index>(b.offsets[i]), len = static_cast<Eigen::Index>(b.length(i));
    EXPECT_EQ(b.observations.middleCols(lo, len), e.observations);
    EXPECT_EQ(b.actions.middleCols(lo, len), e.actions);
    for (Eigen::Index t = 0; t < len; ++t) {
      EXPECT_EQ(b.rewards(lo + t), e.rewards[static_cast<std::size_t>(t)]);
    }
  }
  if (e.theta.size() > 0) {
    EXPECT_EQ(b.parameters.col(static_cast<Eigen::Index>(i)), e.theta);
  }
}

TEST(SamplerRollout, ActionPolicyEpisodesMatchDirectRollouts) {
  const pois::Params task_params = lqg_params();
  const pois::analytic_plugin::Lqg probe(task_params);
  const pois::Context ctx = spaces(probe.observation_space(), probe.action_space());
  pois::Params policy_params = pois::Params::defaults(pois::gaussian_plugin::LinearPolicy::schema());
  policy_params.set("bias", true);
  pois::gaussian_plugin::LinearPolicy policy(policy_params, ctx);
  Eigen::VectorXd theta(policy.parameter_count());
  for (Eigen::Index k = 0; k < theta.size(); ++k) theta(k) = 0.1 * static_cast<double>(k) - 0.35;

  pois::SamplerSettings s;
  s.seed = 17;
  s.episodes = 23;
  s.horizon = 15;
  s.gamma = 0.9;
  s.lanes = 16;  // wide enough for Eigen's blocked products, which round differently
  pois::WorkerPool pool(3);
  pois::Sampler sampler(
      s,
      [&](std::size_t lanes) {
        pois::Context c;
        c.lanes = lanes;
        return std::make_shared<pois::TaskEnvironment<pois::analytic_plugin::Lqg>>(task_params, c);
      },
      [&](std::size_t lanes) {
        return std::make_unique<pois::ActionPolicyActor>(
            std::make_shared<pois::gaussian_plugin::LinearPolicy>(policy_params, ctx), ctx.action_space.dim(),
            lanes);
      },
      pool);
  pois::Batch batch;
  const std::uint64_t iteration = 3;
  sampler.collect(iteration, theta, batch);
  ASSERT_EQ(batch.episodes(), s.episodes);
  for (std::size_t i = 0; i < s.episodes; ++i)
    expect_episode(batch, i,
                   act_rollout<pois::analytic_plugin::Lqg>(task_params, policy, theta, s.seed, iteration, i,
                                                           s.horizon, s.gamma),
                   true);
  // A different iteration draws different episodes.
  pois::Batch other;
  sampler.collect(iteration + 1, theta, other);
  EXPECT_NE(other.returns(0), batch.returns(0));
}

TEST(SamplerRollout, ControllerEpisodesMatchDirectRollouts) {
  const pois::Params task_params = pois::Params::defaults(pois::analytic_plugin::CartPoleClassic::schema());
  const pois::analytic_plugin::CartPoleClassic probe(task_params);
  const pois::Context ctx = spaces(probe.observation_space(), probe.action_space());
  const pois::Params controller_params =
      pois::Params::defaults(pois::gaussian_plugin::LinearController::schema());
  pois::gaussian_plugin::LinearController controller(controller_params, ctx);
  pois::Context hyper_ctx;
  hyper_ctx.parameter_dim = controller.parameter_count();
  const pois::Params hyper_params = pois::Params::defaults(pois::gaussian_plugin::DiagonalGaussian::schema());
  pois::gaussian_plugin::DiagonalGaussian hyperpolicy(hyper_params, hyper_ctx);
  Eigen::VectorXd theta0(controller.parameter_count());
  theta0 << 0.1, 0.5, 2.0, 0.8, 0.0;  // roughly balancing, so lengths vary
  const Eigen::VectorXd rho = hyperpolicy.initial_parameters(theta0);

  pois::SamplerSettings s;
  s.seed = 5;
  s.episodes = 30;
  s.horizon = 200;
  s.lanes = 7;
  s.record_steps = false;
  pois::WorkerPool pool(2);
  pois::Sampler sampler(
      s,
      [&](std::size_t lanes) {
        pois::Context c;
        c.lanes = lanes;
        return std::make_shared<pois::TaskEnvironment<pois::analytic_plugin::CartPoleClassic>>(task_params,
                                                                                               c);
      },
      [&](std::size_t lanes) {
        return std::make_unique<pois::ControllerActor>(
            std::make_shared<pois::gaussian_plugin::LinearController>(controller_params, ctx),
            std::make_shared<pois::gaussian_plugin::DiagonalGaussian>(hyper_params, hyper_ctx), lanes);
      },
      pool);
  pois::Batch batch;
  sampler.collect(2, rho, batch);
  ASSERT_EQ(batch.episodes(), s.episodes);
  std::size_t shortest = s.horizon, longest = 0;
  for (std::size_t i = 0; i < s.episodes; ++i) {
    const Episode e = controller_rollout(task_params, controller, hyperpolicy, rho, s.seed, 2, i, s.horizon);
    expect_episode(batch, i, e, false);
    shortest = std::min(shortest, e.rewards.size());
    longest = std::max(longest, e.rewards.size());
  }
  EXPECT_LT(shortest, longest) << "episodes of equal length would not exercise lane reuse";
}

}  // namespace
