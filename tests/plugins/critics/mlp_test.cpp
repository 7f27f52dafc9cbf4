// The MLP critic: it learns, it is deterministic in its rng, its state round-trips, its
// predictions are column-independent, its loss gradient matches finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <pois/value_function_fit.hpp>
#include "mlp_value_function.hpp"

namespace {

using pois::critics_plugin::MlpValueFunction;

pois::Params params(std::initializer_list<std::pair<const char*, pois::ParamValue>> overrides = {}) {
  pois::Params p = pois::Params::defaults(MlpValueFunction::schema());
  for (const auto& [k, v] : overrides) p.set(k, v);
  return p;
}

MlpValueFunction make(std::size_t obs_dim, const pois::Params& p = params()) {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(obs_dim);
  return MlpValueFunction(p, c);
}

// A smooth 1-D target away from zero mean and unit scale: y = 5 + 3 sin(2 x), x in [-2, 2].
struct Smooth {
  Eigen::MatrixXd x;
  Eigen::VectorXd t, y;
};

Smooth smooth(Eigen::Index n, std::uint64_t seed) {
  pois::Rng rng(seed);
  Smooth s{Eigen::MatrixXd(1, n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    s.x(0, k) = rng.uniform(-2.0, 2.0);
    s.t(k) = static_cast<double>(k % 100);
    s.y(k) = 5.0 + 3.0 * std::sin(2.0 * s.x(0, k));
  }
  return s;
}

double mse(MlpValueFunction& v, const Smooth& s) {
  Eigen::VectorXd values(s.y.size());
  v.predict(s.x, s.t, values);
  return (values - s.y).squaredNorm() / static_cast<double>(s.y.size());
}

double variance(const Eigen::VectorXd& y) {
  return (y.array() - y.mean()).square().mean();
}

}  // namespace

TEST(MlpCritic, PredictsZeroBeforeTheFirstFit) {
  auto v = make(3);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(4, 1.0);
  v.predict(Eigen::MatrixXd::Random(3, 4), Eigen::VectorXd::Zero(4), values);
  EXPECT_TRUE(values.isZero(0.0));
}

TEST(MlpCritic, ReducesItsLossOnASmoothTarget) {
  const Smooth train = smooth(1000, 1), test = smooth(300, 2);
  auto v = make(1, params({{"epochs", std::int64_t{100}}, {"learning_rate", 1e-3}}));
  pois::Rng rng(3);
  pois::fit_in_one_block(v, train.x, train.t, train.y, rng);
  // Against the best constant predictor (the loss of "no critic" after centring).
  EXPECT_LT(mse(v, test), 0.01 * variance(test.y)) << mse(v, test) << " vs " << variance(test.y);
}

TEST(MlpCritic, RepeatedFitsKeepImproving) {
  // With the declared defaults (10 epochs of 64-sample minibatches at 3e-4 per fit), a
  // run's successive fits on fresh batches from one distribution warm-start and improve.
  auto v = make(1);
  pois::Rng rng(4);
  const Smooth test = smooth(300, 5);
  const Smooth b0 = smooth(1000, 10);
  pois::fit_in_one_block(v, b0.x, b0.t, b0.y, rng);
  const double first = mse(v, test);
  for (std::uint64_t i = 11; i < 30; ++i) {
    const Smooth b = smooth(1000, i);
    pois::fit_in_one_block(v, b.x, b.t, b.y, rng);
  }
  EXPECT_LT(mse(v, test), 0.5 * first);
  EXPECT_LT(mse(v, test), 0.01 * variance(test.y));
}

TEST(MlpCritic, IsBitIdenticalForTheSameRng) {
  const Smooth s = smooth(500, 6);
  auto a = make(1), b = make(1), c = make(1);
  pois::Rng ra(7), rb(7), rc(8);
  pois::fit_in_one_block(a, s.x, s.t, s.y, ra);
  pois::fit_in_one_block(b, s.x, s.t, s.y, rb);
  pois::fit_in_one_block(c, s.x, s.t, s.y, rc);
  EXPECT_EQ(a.state(), b.state());
  EXPECT_NE(a.state(), c.state());
  Eigen::VectorXd va(500), vb(500);
  a.predict(s.x, s.t, va);
  b.predict(s.x, s.t, vb);
  EXPECT_EQ(va, vb);
}

TEST(MlpCritic, StateRoundTripsPredictionsAndTheNextFit) {
  const Smooth s = smooth(400, 9), next = smooth(400, 10);
  const auto p = params({{"time_input", true}});
  auto a = make(1, p);
  pois::Rng rng(11);
  pois::fit_in_one_block(a, s.x, s.t, s.y, rng);
  auto b = make(1, p);
  b.restore(a.state());
  EXPECT_EQ(b.state(), a.state());
  Eigen::VectorXd va(400), vb(400);
  a.predict(s.x, s.t, va);
  b.predict(s.x, s.t, vb);
  EXPECT_EQ(va, vb);
  pois::Rng r1 = rng, r2 = rng;
  pois::fit_in_one_block(a, next.x, next.t, next.y, r1);
  pois::fit_in_one_block(b, next.x, next.t, next.y, r2);
  EXPECT_EQ(a.state(), b.state());
  // A state from before the first fit restores "unfitted" (predictions 0, weights drawn at the next fit).
  auto fresh = make(1, p);
  b.restore(fresh.state());
  b.predict(s.x, s.t, vb);
  EXPECT_TRUE(vb.isZero(0.0));
}

TEST(MlpCritic, RestoreRefusesForeignStates) {
  auto v = make(2);
  Eigen::VectorXd s = v.state();
  EXPECT_THROW(v.restore(s.head(s.size() - 1)), std::invalid_argument);
  s(0) = 0.5;
  EXPECT_THROW(v.restore(s), std::invalid_argument);
  EXPECT_THROW(make(1).restore(make(2).state()), std::invalid_argument);
}

TEST(MlpCritic, PredictIsColumnIndependent) {
  // 600 columns: more than one 256-column chunk of predict, with a remainder.
  pois::Rng data(12);
  Eigen::MatrixXd obs(3, 600);
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = data.normal();
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(600, 0, 599);
  const Eigen::VectorXd y = obs.colwise().squaredNorm().transpose();
  auto v = make(3, params({{"time_input", true}}));
  pois::Rng rng(13);
  pois::fit_in_one_block(v, obs, t, y, rng);
  Eigen::VectorXd all(600);
  v.predict(obs, t, all);
  for (Eigen::Index k : {0, 1, 255, 256, 257, 511, 599}) {
    Eigen::VectorXd one(1);
    v.predict(obs.col(k), t.segment(k, 1), one);
    EXPECT_EQ(one(0), all(k)) << k;
    Eigen::VectorXd some(5);
    const Eigen::Index first = std::min<Eigen::Index>(k, 595);
    v.predict(obs.middleCols(first, 5), t.segment(first, 5), some);
    EXPECT_EQ(some(k - first), all(k)) << k;
  }
}

TEST(MlpCritic, LossGradientMatchesCentralDifferences) {
  const auto p =
      params({{"hidden", std::vector<double>{5.0, 3.0}}, {"time_input", true}, {"epochs", std::int64_t{1}}});
  auto v = make(2, p);
  pois::Rng data(14);
  Eigen::MatrixXd obs(2, 40);
  for (Eigen::Index k = 0; k < obs.size(); ++k) obs.data()[k] = data.normal(0.0, 3.0);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0, 39);
  Eigen::VectorXd z(40);
  for (Eigen::Index k = 0; k < 40; ++k) z(k) = data.normal();
  pois::Rng rng(15);
  pois::fit_in_one_block(v, obs, t, z, rng);  // draws the weights and the input moments
  Eigen::MatrixXd inputs(v.input_dim(), 40);
  v.network_inputs(obs, t, inputs);
  const Eigen::VectorXd w = v.weights();
  Eigen::VectorXd g(w.size()), scratch(w.size());
  const double f0 = v.loss(w, inputs, z, g);
  EXPECT_GT(f0, 0.0);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    Eigen::VectorXd wp = w, wm = w;
    wp(i) += h;
    wm(i) -= h;
    const double fd = (v.loss(wp, inputs, z, scratch) - v.loss(wm, inputs, z, scratch)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-7 + 1e-6 * std::abs(fd)) << "parameter " << i;
  }
}

TEST(MlpCritic, MovingTargetStatisticsKeepThePredictions) {
  // A learning rate too small to move any weight and fixed inputs: the second fit only
  // moves the target moments (new targets 10x larger and shifted), and the output layer's
  // rescaling keeps every prediction.
  const Smooth s = smooth(300, 16);
  auto v = make(1, params({{"learning_rate", 1e-300}, {"normalize_observations", false}}));
  pois::Rng rng(17);
  pois::fit_in_one_block(v, s.x, s.t, s.y, rng);
  Eigen::VectorXd before(300), after(300);
  v.predict(s.x, s.t, before);
  const Eigen::VectorXd shifted = (10.0 * s.y.array() + 100.0).matrix();
  pois::fit_in_one_block(v, s.x, s.t, shifted, rng);
  v.predict(s.x, s.t, after);
  EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-9 * before.cwiseAbs().maxCoeff());
}

TEST(MlpCritic, RefusesBadShapesAndHiddenSizes) {
  auto v = make(2);
  pois::Rng rng(1);
  EXPECT_THROW(pois::fit_in_one_block(v, Eigen::MatrixXd::Zero(3, 4), Eigen::VectorXd::Zero(4),
                                      Eigen::VectorXd::Zero(4), rng),
               std::invalid_argument);
  Eigen::VectorXd three(3);
  EXPECT_THROW(v.predict(Eigen::MatrixXd::Zero(2, 4), Eigen::VectorXd::Zero(4), three),
               std::invalid_argument);
  EXPECT_THROW(make(2, params({{"hidden", std::vector<double>{2.5}}})), std::invalid_argument);
}

TEST(MlpCritic, EachEpochTakesFloorOfTOverMinibatchStepsAndAtLeastOne) {
  // state(1) counts Adam steps: 10 epochs of floor(130 / 64) = 2 steps, then of 1 step
  // for a batch smaller than a minibatch.
  auto v = make(1);
  pois::Rng rng(18);
  const Smooth a = smooth(130, 19), b = smooth(10, 20);
  pois::fit_in_one_block(v, a.x, a.t, a.y, rng);
  EXPECT_EQ(v.state()(1), 20.0);
  pois::fit_in_one_block(v, b.x, b.t, b.y, rng);
  EXPECT_EQ(v.state()(1), 30.0);
}

TEST(MlpCritic, FitDoesNotDependOnWhereTheHostsPartialLies) {
  // The host's partial buffer lies wherever the heap put it (a std::vector: 16-byte
  // aligned). Each round's partial here starts 0 to 7 doubles into a 64-byte aligned
  // buffer; the fit must come out the same bits at every offset. 11 observations, so that
  // the moment rounds' row sums span a full AVX-512 packet and a remainder.
  constexpr Eigen::Index dim = 11, t = 300;
  pois::Rng data(21);
  Eigen::MatrixXd x(dim, t);
  Eigen::VectorXd steps(t), y(t);
  for (Eigen::Index k = 0; k < t; ++k) {
    for (Eigen::Index i = 0; i < dim; ++i) x(i, k) = 3.0 * data.normal() + static_cast<double>(i);
    steps(k) = static_cast<double>(k % 100);
    y(k) = 10.0 * data.normal() + 50.0;
  }
  const std::vector<Eigen::Index> blocks{0, 37, 150, 151, 233};
  Eigen::VectorXd reference;
  for (Eigen::Index offset = 0; offset < 8; ++offset) {
    auto v = make(static_cast<std::size_t>(dim), params({{"epochs", std::int64_t{2}}}));
    pois::Rng rng(22);
    for (int fit = 0; fit < 2; ++fit) {  // the second fit moves the running moments
      v.begin_fit(t, rng);
      pois::FitRound round;
      while (v.next_round(round)) {
        const Eigen::VectorXd sum = pois::round_sum_in_blocks(v, round, x, steps, y, blocks);
        // round_sum_in_blocks' partials are Eigen's (aligned); redo them at `offset`.
        Eigen::VectorXd buffer = Eigen::VectorXd::Zero(round.sum_size + 8),
                        total = Eigen::VectorXd::Zero(round.sum_size);
        auto out = buffer.segment(offset, round.sum_size);
        for (std::size_t b = 0; b < blocks.size(); ++b) {
          const Eigen::Index first = blocks[b], end = b + 1 < blocks.size() ? blocks[b + 1] : t;
          std::vector<Eigen::Index> members;
          for (const Eigen::Index c : round.columns)
            if (c >= first && c < end) members.push_back(c);
          if (round.all_columns) {
            v.add_partial(x.middleCols(first, end - first), steps.segment(first, end - first),
                          y.segment(first, end - first), out);
          } else {
            if (members.empty()) continue;
            Eigen::MatrixXd gx(dim, static_cast<Eigen::Index>(members.size()));
            Eigen::VectorXd gs(gx.cols()), gy(gx.cols());
            for (Eigen::Index k = 0; k < gx.cols(); ++k) {
              const Eigen::Index c = members[static_cast<std::size_t>(k)];
              gx.col(k) = x.col(c);
              gs(k) = steps(c);
              gy(k) = y(c);
            }
            v.add_partial(gx, gs, gy, out);
          }
          total += out;
          out.setZero();
        }
        // The aligned driver and this one add the same partials in the same order.
        ASSERT_EQ(total, sum) << "offset " << offset;
        v.finish_round(total);
      }
    }
    if (offset == 0)
      reference = v.state();
    else
      EXPECT_EQ(v.state(), reference) << "offset " << offset << " doubles";
  }
}
