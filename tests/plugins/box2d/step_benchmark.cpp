// Cost of an environment step through pois::TaskEnvironment (what the plugin runs)
// against a raw Box2D loop stepping the same cart-pole world, built here by hand.
// Target: task / raw <= 1.2.
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"
#include "pois/environment.hpp"

using namespace pois::box2d;

namespace {

// Both loops start from the same upright pole at rest, apply zero force and step the same
// world: the float-rounding wobble topples the pole after a few seconds in both, and both
// go on stepping it (the task only flags the step terminal), so they do the same work.
void BM_CartPoleTaskStep(benchmark::State& state) {
  pois::TaskEnvironment<CartPole> env(pois::Params::defaults(CartPole::schema()), pois::Context{});
  double obs[4], reward = 0.0;
  env.task(0).set_state(CartPoleState{}, obs);
  pois::Rng rng(1);
  const double action = 0.0;
  const std::uint8_t active = 1;
  std::uint8_t terminal = 0;
  for (auto _ : state) {
    env.step(&action, &active, &rng, obs, &reward, &terminal);
    benchmark::DoNotOptimize(obs);
    benchmark::DoNotOptimize(reward);
  }
}
BENCHMARK(BM_CartPoleTaskStep);

void BM_CartPoleRawBox2dStep(benchmark::State& state) {
  const float cw = 4.0f / std::sqrt(12.0f), ch = 3.0f / std::sqrt(12.0f);
  b2World world(b2Vec2(0.0f, -10.0f));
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
  def.position.Set(0.0f, 0.5f * ch);
  b2Body* cart = world.CreateBody(&def);
  box.SetAsBox(0.5f * cw, 0.5f * ch);
  fd.density = 1.0f / (cw * ch);
  fd.friction = 0.0005f;
  fd.filter.groupIndex = 0;
  cart->CreateFixture(&fd);
  def.position.Set(0.0f, ch);
  b2Body* pole = world.CreateBody(&def);
  box.SetAsBox(0.05f, 0.5f, b2Vec2(0.0f, 0.5f), 0.0f);
  fd.density = 1.0f;
  fd.filter.groupIndex = -1;
  pole->CreateFixture(&fd);
  b2PrismaticJointDef pj;
  pj.Initialize(track, cart, cart->GetPosition(), b2Vec2(1.0f, 0.0f));
  world.CreateJoint(&pj);
  b2RevoluteJointDef rj;
  rj.Initialize(cart, pole, pole->GetPosition());
  world.CreateJoint(&rj);

  double obs[4], reward = 0.0;
  const double action = 0.0;
  for (auto _ : state) {
    const double force = std::fmin(std::fmax(10.0 * action, -10.0), 10.0);
    cart->ApplyForce(b2Vec2(static_cast<float>(force), 0.0f), cart->GetWorldCenter(), true);
    world.Step(0.05f, 8, 3);
    obs[0] = cart->GetPosition().x;
    obs[1] = cart->GetLinearVelocity().x;
    obs[2] = pole->GetAngle();
    obs[3] = pole->GetAngularVelocity();
    reward = 10.0 - (1.0 - std::cos(obs[2])) - 1e-5 * force * force;
    benchmark::DoNotOptimize(obs);
    benchmark::DoNotOptimize(reward);
  }
}
BENCHMARK(BM_CartPoleRawBox2dStep);

// Every task with a swinging action, resets included (fresh world per episode).
template <class T>
void BM_TaskEpisodeStep(benchmark::State& state) {
  pois::TaskEnvironment<T> env(pois::Params::defaults(T::schema()), pois::Context{});
  std::vector<double> obs(env.observation_space().dim());
  pois::Rng rng(1);
  env.reset(0, rng, obs.data());
  const std::uint8_t active = 1;
  double reward = 0.0;
  std::uint8_t terminal = 0;
  std::int64_t t = 0, resets = 0;
  for (auto _ : state) {
    const double action = std::sin(0.05 * static_cast<double>(t++));
    env.step(&action, &active, &rng, obs.data(), &reward, &terminal);
    if (terminal || t % 500 == 0) {
      env.reset(0, rng, obs.data());
      ++resets;
    }
    benchmark::DoNotOptimize(obs.data());
  }
  state.counters["resets_per_step"] = static_cast<double>(resets) / static_cast<double>(t);
}
BENCHMARK(BM_TaskEpisodeStep<CartPole>);
BENCHMARK(BM_TaskEpisodeStep<InvertedPendulum>);
BENCHMARK(BM_TaskEpisodeStep<MountainCar>);
BENCHMARK(BM_TaskEpisodeStep<Acrobot>);
BENCHMARK(BM_TaskEpisodeStep<DoubleInvertedPendulum>);

// Mountain Car without time-of-impact sub-stepping (continuous_physics = false).
void BM_MountainCarDiscreteStep(benchmark::State& state) {
  pois::Params p = pois::Params::defaults(MountainCar::schema());
  p.set("continuous_physics", false);
  MountainCar task(p);
  pois::Rng rng(1);
  double obs[2];
  task.reset(rng, obs);
  std::int64_t t = 0;
  for (auto _ : state) {
    const double action = std::sin(0.05 * static_cast<double>(t++));
    if (task.step(&action, rng, obs).terminal || t % 500 == 0) task.reset(rng, obs);
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_MountainCarDiscreteStep);

void BM_CartPoleReset(benchmark::State& state) {
  CartPole task(pois::Params::defaults(CartPole::schema()));
  pois::Rng rng(1);
  double obs[4];
  for (auto _ : state) {
    task.reset(rng, obs);
    benchmark::DoNotOptimize(obs);
  }
}
BENCHMARK(BM_CartPoleReset);

}  // namespace

BENCHMARK_MAIN();
