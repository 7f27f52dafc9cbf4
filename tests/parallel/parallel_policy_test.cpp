// ParallelPolicy gives the same bits for any number of workers, forward equals one
// whole-batch call, backward equals it to rounding, and A-POIS evaluations through it
// are identical whether or not they run in parallel.
#include "pois/algorithms/parallel_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <memory>

#include "a_pois.hpp"
#include "mlp_policy.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

namespace {

using pois::gaussian_plugin::MlpPolicy;

using pois::testing::spaces;

pois::Params small_network() {
  pois::Params p = pois::Params::defaults(MlpPolicy::schema());
  p.set("hidden", std::vector<double>{9.0, 5.0});
  return p;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

void expect_bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index k = 0; k < a.size(); ++k)
    ASSERT_EQ(bits(a.data()[k]), bits(b.data()[k])) << what << ", entry " << k;
}

// Counts the instances a ParallelPolicy asks for.
struct Instances {
  pois::Params params = small_network();
  pois::Context ctx = spaces(3, 2);
  int made = 0;
  pois::ParallelPolicy::Factory factory() {
    return [this] {
      ++made;
      return std::make_shared<MlpPolicy>(params, ctx);
    };
  }
};

struct Fixture {
  Instances instances;
  MlpPolicy primary{instances.params, instances.ctx};
  Eigen::VectorXd theta;
  Eigen::MatrixXd observations, upstream;
  std::vector<std::size_t> offsets{0};
  explicit Fixture(Eigen::Index t) {
    pois::Rng rng(21);
    theta = primary.initial_parameters(rng);
    observations = Eigen::MatrixXd::Random(3, t) * 3.0;
    upstream = Eigen::MatrixXd::Random(4, t);
    for (std::size_t i = 0; offsets.back() < static_cast<std::size_t>(t); ++i)
      offsets.push_back(
          std::min<std::size_t>(static_cast<std::size_t>(t), offsets.back() + 1 + (i * 7) % 23));
  }
};

struct Outputs {
  Eigen::MatrixXd distribution, gradient, scores;
};

Outputs evaluate(Fixture& f, pois::ParallelPolicy& p) {
  Outputs o;
  o.distribution.resize(4, f.observations.cols());
  p.forward(f.theta, f.observations, o.distribution);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(f.theta.size());
  p.backward(f.theta, f.observations, f.upstream, g);
  o.gradient = g;
  o.scores.setZero(f.theta.size(), static_cast<Eigen::Index>(f.offsets.size() - 1));
  p.backward_segments(f.theta, f.observations, f.upstream, f.offsets, o.scores);
  return o;
}

void expect_same_outputs(const Outputs& a, const Outputs& b) {
  expect_bitwise_equal(a.distribution, b.distribution, "forward");
  expect_bitwise_equal(a.gradient, b.gradient, "backward");
  expect_bitwise_equal(a.scores, b.scores, "segments");
}

TEST(ParallelPolicy, ChunkedForwardEqualsOneCallAndBackwardEqualsItToRounding) {
  Fixture f(1000);
  pois::ParallelPolicy chunked(f.primary, f.instances.factory(), nullptr, 64);
  const Outputs o = evaluate(f, chunked);

  MlpPolicy whole(f.instances.params, f.instances.ctx);
  Eigen::MatrixXd dist(4, 1000);
  whole.forward(f.theta, f.observations, dist);
  expect_bitwise_equal(o.distribution, dist, "forward");
  Eigen::VectorXd g = Eigen::VectorXd::Zero(f.theta.size());
  whole.backward(f.theta, f.observations, f.upstream, g);
  EXPECT_LT((o.gradient - g).norm(), 1e-12 * g.norm());
  EXPECT_GT(g.norm(), 0.0);
  // Each segment's score is that segment's own backward pass.
  for (std::size_t i = 0; i + 1 < f.offsets.size(); ++i) {
    const auto lo = static_cast<Eigen::Index>(f.offsets[i]);
    const auto len = static_cast<Eigen::Index>(f.offsets[i + 1]) - lo;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(f.theta.size());
    whole.backward(f.theta, f.observations.middleCols(lo, len), f.upstream.middleCols(lo, len), s);
    ASSERT_EQ(o.scores.col(static_cast<Eigen::Index>(i)), s) << "segment " << i;
  }
  // 1000 columns in chunks of 64: 16 chunks, the primary serves the first.
  EXPECT_EQ(f.instances.made, 15);
}

TEST(ParallelPolicy, ResultsAreBitIdenticalForAnyNumberOfWorkers) {
  Fixture f(1000);
  pois::ParallelPolicy serial(f.primary, f.instances.factory(), nullptr, 64);
  const Outputs reference = evaluate(f, serial);
  for (std::size_t workers : {1u, 2u, 3u, 5u}) {
    SCOPED_TRACE(std::to_string(workers) + " workers");
    pois::WorkerPool pool(workers);
    MlpPolicy primary(f.instances.params, f.instances.ctx);
    pois::ParallelPolicy parallel(primary, f.instances.factory(), &pool, 64);
    for (int repeat = 0; repeat < 3; ++repeat)  // scheduling differs between repeats
      expect_same_outputs(evaluate(f, parallel), reference);
  }
}

TEST(ParallelPolicy, WithoutAFactoryThePrimaryServesEveryChunkWithTheSameResults) {
  Fixture f(300);
  pois::ParallelPolicy with_instances(f.primary, f.instances.factory(), nullptr, 32);
  const Outputs reference = evaluate(f, with_instances);
  MlpPolicy alone(f.instances.params, f.instances.ctx);
  pois::WorkerPool pool(2);  // unused: one instance cannot serve two threads
  pois::ParallelPolicy primary_only(alone, {}, &pool, 32);
  expect_same_outputs(evaluate(f, primary_only), reference);
}

TEST(ParallelPolicy, AFactoryMakingAnotherPolicyIsRefused) {
  Fixture f(300);
  pois::Params other = pois::Params::defaults(MlpPolicy::schema());
  other.set("hidden", std::vector<double>{4.0});
  pois::ParallelPolicy p(
      f.primary, [&] { return std::make_shared<MlpPolicy>(other, f.instances.ctx); }, nullptr, 32);
  Eigen::MatrixXd dist(4, 300);
  EXPECT_THROW(p.forward(f.theta, f.observations, dist), std::runtime_error);
  EXPECT_THROW(pois::ParallelPolicy(f.primary, {}, nullptr, 0), std::invalid_argument);
}

// An MLP policy that remembers the widest backward pass it was given: instance scratch
// grows to that width, so it says which later calls can still allocate.
class WidthRecordingPolicy final : public pois::ActionPolicy {
 public:
  WidthRecordingPolicy(const pois::Params& p, const pois::Context& c) : inner_(p, c) {}
  std::string_view family() const override { return inner_.family(); }
  std::size_t parameter_count() const override { return inner_.parameter_count(); }
  Eigen::VectorXd initial_parameters(pois::Rng& rng) const override { return inner_.initial_parameters(rng); }
  void forward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& o,
               Eigen::Ref<Eigen::MatrixXd> d) override {
    inner_.forward(theta, o, d);
  }
  void backward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& o,
                const Eigen::Ref<const Eigen::MatrixXd>& u, Eigen::Ref<Eigen::VectorXd> g) override {
    widest = std::max(widest, o.cols());
    inner_.backward(theta, o, u, g);
  }
  Eigen::Index widest = 0;

 private:
  MlpPolicy inner_;
};

// Which worker takes which segment depends on timing. After one call every worker's
// instance has seen the longest segment, so no later call grows a scratch buffer (the
// allocation test of the parallel A-POIS surrogate flaked on this), and the sizing
// passes change no score.
TEST(ParallelPolicy, EveryWorkersInstanceSeesTheLongestSegmentInTheFirstCall) {
  // Short segments and one long one, which only one worker can take.
  Fixture f(600);
  const Eigen::Index longest = 40;
  f.offsets = {0};
  while (f.offsets.back() < 600) {
    const std::size_t len = f.offsets.size() == 60 ? longest : 1 + f.offsets.size() % 5;
    f.offsets.push_back(std::min<std::size_t>(600, f.offsets.back() + len));
  }
  std::vector<std::shared_ptr<WidthRecordingPolicy>> made;
  WidthRecordingPolicy primary(f.instances.params, f.instances.ctx);
  const auto factory = [&] {
    made.push_back(std::make_shared<WidthRecordingPolicy>(f.instances.params, f.instances.ctx));
    return made.back();
  };
  for (std::size_t workers : {2u, 3u}) {
    SCOPED_TRACE(std::to_string(workers) + " workers");
    made.clear();
    primary.widest = 0;
    pois::WorkerPool pool(workers);
    pois::ParallelPolicy p(primary, factory, &pool, 1 << 20);
    Eigen::MatrixXd scores =
        Eigen::MatrixXd::Zero(f.theta.size(), static_cast<Eigen::Index>(f.offsets.size() - 1));
    p.backward_segments(f.theta, f.observations, f.upstream, f.offsets, scores);
    ASSERT_GE(made.size() + 1, workers);
    EXPECT_EQ(primary.widest, longest);
    for (std::size_t w = 0; w + 1 < workers; ++w) EXPECT_EQ(made[w]->widest, longest) << "worker " << w + 1;
    Outputs serial;
    pois::ParallelPolicy one(f.primary, f.instances.factory(), nullptr, 1 << 20);
    serial.scores.setZero(f.theta.size(), static_cast<Eigen::Index>(f.offsets.size() - 1));
    one.backward_segments(f.theta, f.observations, f.upstream, f.offsets, serial.scores);
    expect_bitwise_equal(scores, serial.scores, "segments");
  }
}

// A whole A-POIS offline evaluation (value, all gradients, natural direction) on a batch
// of several chunks: identical bits serially, with instances, and on 2 or 3 workers.
TEST(ParallelPolicy, APoisSurrogateIsTheSameOnAnyNumberOfWorkers) {
  Instances instances;
  MlpPolicy behaviour(instances.params, instances.ctx);
  pois::Rng rng(8);
  const Eigen::VectorXd theta = behaviour.initial_parameters(rng);
  const pois::Batch batch =
      pois::testing::action_batch(behaviour, theta, Eigen::MatrixXd::Ones(2, 3), 150, 80, rng);
  ASSERT_GT(batch.timesteps(), 2 * static_cast<std::size_t>(pois::ParallelPolicy::default_chunk_columns));
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  pois::PoisSettings s = pois::a_pois_defaults();
  s.natural_gradient = true;
  s.cg_iterations = 5;
  Eigen::VectorXd x = theta;
  for (Eigen::Index k = 0; k < x.size(); ++k) x(k) += 0.01 * std::sin(static_cast<double>(k));

  struct Result {
    pois::SurrogatePoint at;
    Eigen::VectorXd direction;
  };
  const auto run = [&](pois::ParallelPolicy::Factory factory, pois::WorkerPool* pool) {
    MlpPolicy policy(instances.params, instances.ctx);
    pois::APoisSurrogate f(policy, d2, s, std::move(factory), pool);
    f.prepare(theta, batch);
    Result r;
    EXPECT_TRUE(f.evaluate(x, r.at, pois::Derivatives::value_gradient_and_parts));
    f.direction(x, r.at.gradient, r.direction);
    return r;
  };
  const Result reference = run({}, nullptr);
  ASSERT_TRUE(std::isfinite(reference.at.value));
  ASSERT_GT(reference.at.gradient.norm(), 0.0);
  for (std::size_t workers : {1u, 2u, 3u}) {
    SCOPED_TRACE(std::to_string(workers) + " workers");
    pois::WorkerPool pool(workers);
    const Result r = run(instances.factory(), &pool);
    EXPECT_EQ(bits(r.at.value), bits(reference.at.value));
    EXPECT_EQ(bits(r.at.estimate), bits(reference.at.estimate));
    EXPECT_EQ(bits(r.at.divergence), bits(reference.at.divergence));
    expect_bitwise_equal(r.at.gradient, reference.at.gradient, "gradient");
    expect_bitwise_equal(r.at.estimate_gradient, reference.at.estimate_gradient, "estimate gradient");
    expect_bitwise_equal(r.at.divergence_gradient, reference.at.divergence_gradient, "divergence gradient");
    expect_bitwise_equal(r.direction, reference.direction, "natural direction");
  }
}

}  // namespace
