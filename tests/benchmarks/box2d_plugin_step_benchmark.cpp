// (a) Cost of a cart-pole environment step through the box2d plugin as the run loop calls
// it (the library loaded at run time by pois::Registry, the component created by
// pois::PluginLibrary, wrapped by guard_component, called through pois::Environment)
// against a raw Box2D loop stepping the same world, built here by hand.
// Target: plugin / raw <= 1.2.
//
//   build/tests/benchmarks/box2d_plugin_step_benchmark --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "pois/environment.hpp"
#include "pois/rng.hpp"
#include "registry/guarded.hpp"
#include "registry/plugin_library.hpp"
#include "registry/registry.hpp"

namespace {

// The cart-pole state both loops start from: a reset of the plugin's task (seed 1).
struct Start {
  double x = 0, x_dot = 0, theta = 0, theta_dot = 0;
};

// Keeps the registry (and so the library) alive as long as the environment.
struct PluginEnvironment {
  std::unique_ptr<pois::Registry> registry;
  std::shared_ptr<pois::Environment> environment;
};

PluginEnvironment load_cartpole(std::size_t lanes) {
  PluginEnvironment p;
  p.registry = std::make_unique<pois::Registry>();
  const std::shared_ptr<pois::PluginLibrary> library = p.registry->load("box2d");
  const pois::ComponentInfo* info = library->find("cartpole");
  if (!info) throw std::runtime_error("the box2d plugin has no cartpole");
  pois::Context context;
  context.lanes = lanes;
  auto inner = library->create(*info, pois::Params::defaults(info->schema), context);
  p.environment = std::static_pointer_cast<pois::Environment>(
      pois::guard_component(pois::Kind::environment, std::move(inner), "box2d/cartpole"));
  return p;
}

Start reset_start(pois::Environment& env, std::vector<double>& obs) {
  pois::Rng rng(1);
  for (std::size_t k = 0; k < env.lanes(); ++k) env.reset(k, rng, obs.data() + 4 * k);
  return {obs[0], obs[1], obs[2], obs[3]};
}

// Both loops apply zero force from the same start: the pole falls in both, and both go on
// stepping the world (the task only flags the step terminal), so they do the same work.
void BM_CartPolePluginStep(benchmark::State& state) {
  const std::size_t lanes = static_cast<std::size_t>(state.range(0));
  PluginEnvironment p = load_cartpole(lanes);
  pois::Environment& env = *p.environment;
  std::vector<double> obs(4 * lanes), rewards(lanes), actions(lanes, 0.0);
  std::vector<std::uint8_t> active(lanes, 1), terminals(lanes, 0);
  std::vector<pois::Rng> rngs(lanes, pois::Rng(2));
  reset_start(env, obs);
  for (auto _ : state) {
    env.step(actions.data(), active.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
    benchmark::DoNotOptimize(obs.data());
    benchmark::DoNotOptimize(rewards.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(lanes));
  state.counters["ns_per_lane_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(lanes),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CartPolePluginStep)->Arg(1)->Arg(16);

// rllab's cart-pole world built by hand as the plugin builds it, in state `s`.
struct RawCartPole {
  explicit RawCartPole(const Start& s) : world(b2Vec2(0.0f, -10.0f)) {
    // 4/sqrt(12) x 3/sqrt(12) m (area 1), rounded to float as the plugin rounds them.
    const double cart_w = 1.1547005383792515, cart_h = 0.8660254037844386;
    const float cw = static_cast<float>(cart_w), ch = static_cast<float>(cart_h);
    world.SetAllowSleeping(false);
    b2BodyDef def;
    def.position.Set(0.0f, -0.1f);
    b2Body* track = world.CreateBody(&def);
    b2PolygonShape box;
    box.SetAsBox(100.0f, 0.1f);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.friction = 0.000002f;
    fd.filter.groupIndex = -1;
    track->CreateFixture(&fd);
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(s.x), 0.5f * ch);
    cart = world.CreateBody(&def);
    box.SetAsBox(0.5f * cw, 0.5f * ch);
    fd.density = static_cast<float>(1.0 / (cart_w * cart_h));
    fd.friction = 0.0005f;
    fd.filter.groupIndex = 0;
    cart->CreateFixture(&fd);
    def.position.Set(static_cast<float>(s.x), ch);
    def.angle = static_cast<float>(s.theta);
    pole = world.CreateBody(&def);
    box.SetAsBox(0.05f, 0.5f, b2Vec2(0.0f, 0.5f), 0.0f);
    fd.density = static_cast<float>(0.1 / (0.1 * 1.0));  // pole mass 0.1 kg over its 0.1 x 1.0 m area
    fd.friction = 0.000002f;
    fd.filter.groupIndex = -1;
    pole->CreateFixture(&fd);
    b2PrismaticJointDef pj;
    pj.Initialize(track, cart, cart->GetPosition(), b2Vec2(1.0f, 0.0f));
    world.CreateJoint(&pj);
    b2RevoluteJointDef rj;
    rj.Initialize(cart, pole, pole->GetPosition());
    world.CreateJoint(&rj);
    const b2Vec2 v_cart(static_cast<float>(s.x_dot), 0.0f);
    const float w = static_cast<float>(s.theta_dot);
    cart->SetLinearVelocity(v_cart);
    pole->SetLinearVelocity(v_cart + b2Cross(w, pole->GetWorldCenter() - pole->GetPosition()));
    pole->SetAngularVelocity(w);
    world.Step(0.0f, 8, 3);
  }
  // One environment step: force, world step, observation, reward.
  double step(double action, double* obs) {
    const double force = std::fmin(std::fmax(10.0 * action, -10.0), 10.0);
    cart->ApplyForce(b2Vec2(static_cast<float>(force), 0.0f), cart->GetWorldCenter(), true);
    world.Step(0.05f, 8, 3);
    obs[0] = cart->GetPosition().x;
    obs[1] = cart->GetLinearVelocity().x;
    obs[2] = std::remainder(static_cast<double>(pole->GetAngle()), 2.0 * M_PI);
    obs[3] = pole->GetAngularVelocity();
    return 10.0 - (1.0 - std::cos(obs[2])) - 1e-5 * force * force;
  }
  b2World world;
  b2Body* cart = nullptr;
  b2Body* pole = nullptr;
};

// The raw world is the plugin's: 200 steps from the same start give the same positions
// and velocities (the pole has fallen by then).
bool same_world_as_plugin() {
  PluginEnvironment p = load_cartpole(1);
  std::vector<double> obs(4), raw_obs(4);
  RawCartPole raw(reset_start(*p.environment, obs));
  pois::Rng rng(2);
  const double action = 0.0;
  const std::uint8_t active = 1;
  std::uint8_t terminal = 0;
  double reward = 0.0;
  for (int t = 0; t < 200; ++t) {
    p.environment->step(&action, &active, &rng, obs.data(), &reward, &terminal);
    raw.step(action, raw_obs.data());
    if (obs != raw_obs) return false;
  }
  return true;
}

void BM_CartPoleRawBox2dStep(benchmark::State& state) {
  if (!same_world_as_plugin()) {
    state.SkipWithError("the raw world does not reproduce the plugin's trajectory");
    return;
  }
  std::vector<double> start_obs(4);
  Start s;
  {
    PluginEnvironment p = load_cartpole(1);
    s = reset_start(*p.environment, start_obs);
  }
  RawCartPole raw(s);
  double obs[4], reward = 0.0;
  const double action = 0.0;
  for (auto _ : state) {
    reward = raw.step(action, obs);
    benchmark::DoNotOptimize(obs);
    benchmark::DoNotOptimize(reward);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_CartPoleRawBox2dStep);

}  // namespace
