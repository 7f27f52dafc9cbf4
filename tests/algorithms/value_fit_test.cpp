// The host's critic fit (algorithms/shared/value_fit): the same bits for any number of
// ranks (simulated by one thread per rank, each holding only its own columns, the others
// NaN), the same numbers as a whole-batch computation to rounding, each add_partial call
// within one block, and predictions made block by block.
#include "pois/algorithms/value_fit.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <Eigen/Cholesky>

#include "linear_feature_baseline.hpp"
#include "mlp_value_function.hpp"
#include "pois/algorithms/advantages.hpp"

namespace {

using pois::critics_plugin::LinearFeatureBaseline;
using pois::critics_plugin::MlpValueFunction;

constexpr Eigen::Index obs_dim = 3;

// K ranks as K threads: ordered_sum passes a token in rank order, each rank adding its
// partials to the chain in turn (as the MPI chain does), then every rank reads the total.
class RankChain {
 public:
  explicit RankChain(int size) : size_(size) {}
  void ordered_sum(int rank, std::uint64_t call, const double* partials, std::size_t n, std::size_t count,
                   double* acc) {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [&] { return done_ == call && turn_ == rank; });
    if (rank == 0) chain_.assign(acc, acc + n);
    for (std::size_t j = 0; j < count; ++j)
      for (std::size_t i = 0; i < n; ++i) chain_[i] += partials[j * n + i];
    if (rank + 1 == size_) {
      result_ = chain_;
      turn_ = 0;
      ++done_;
    } else {
      ++turn_;
    }
    ready_.notify_all();
    ready_.wait(lock, [&] { return done_ > call; });
    std::copy(result_.begin(), result_.end(), acc);
  }

 private:
  int size_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::uint64_t done_ = 0;
  int turn_ = 0;
  std::vector<double> chain_, result_;
};

class SimulatedRank final : public pois::Communicator {
 public:
  SimulatedRank(int rank, int size, RankChain& chain) : rank_(rank), size_(size), chain_(chain) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::string& local) override { return {local}; }
  void all_gather(const std::vector<double>&, std::vector<double>&, std::vector<std::size_t>&) override {
    throw std::logic_error("not simulated");
  }
  void broadcast(std::string&, int) override {}
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override {
    chain_.ordered_sum(rank_, calls_++, partials, n, count, acc);
  }

 private:
  int rank_, size_;
  RankChain& chain_;
  std::uint64_t calls_ = 0;
};

// A batch of `episodes` episodes of 1..40 steps; targets a smooth function of the state
// and the time step.
struct Data {
  pois::Batch batch;
  Eigen::VectorXd time_steps, targets;
};

Data make_data(std::size_t episodes, std::uint32_t seed, double target_scale = 1.0) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> length(1, 40);
  std::normal_distribution<double> normal(0.0, 1.0);
  Data d;
  d.batch.offsets = {0};
  for (std::size_t i = 0; i < episodes; ++i) d.batch.offsets.push_back(d.batch.offsets.back() + length(gen));
  const auto t = static_cast<Eigen::Index>(d.batch.timesteps());
  d.batch.observations.resize(obs_dim, t);
  for (Eigen::Index k = 0; k < d.batch.observations.size(); ++k) d.batch.observations.data()[k] = normal(gen);
  pois::episode_time_steps(d.batch, d.time_steps);
  d.targets.resize(t);
  for (Eigen::Index k = 0; k < t; ++k) {
    const auto o = d.batch.observations.col(k);
    d.targets(k) = target_scale * (3.0 + std::sin(o(0)) + 0.5 * o(1) * o(2) + 0.05 * d.time_steps(k));
  }
  return d;
}

pois::Context context() {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(obs_dim);
  return c;
}

using Factory = std::function<std::unique_ptr<pois::ValueFunction>()>;

Factory linear_feature() {
  return [] {
    return std::make_unique<LinearFeatureBaseline>(pois::Params::defaults(LinearFeatureBaseline::schema()),
                                                   context());
  };
}

Factory mlp(std::int64_t epochs = 2) {
  return [epochs] {
    pois::Params p = pois::Params::defaults(MlpValueFunction::schema());
    p.set("hidden", std::vector<double>{16.0, 8.0});
    p.set("epochs", epochs);
    p.set("minibatch", std::int64_t{32});
    p.set("time_input", true);
    return std::make_unique<MlpValueFunction>(p, context());
  };
}

// Two fits (the second warm-starts) on two batches, in one process: the critic's state.
Eigen::VectorXd fit_twice(pois::ValueFunction& critic, const std::vector<Data>& data,
                          pois::Communicator* comm, bool only_local_columns) {
  pois::BlockSums sums;
  for (std::size_t f = 0; f < data.size(); ++f) {
    Data d = data[f];
    sums.set_layout(d.batch, comm);
    if (only_local_columns) {
      // What a rank holds: its own columns; the rest NaN (critics refuse non-finite inputs).
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (Eigen::Index c = 0; c < d.targets.size(); ++c) {
        if (c >= sums.first_column() && c < sums.end_column()) continue;
        d.batch.observations.col(c).setConstant(nan);
        d.time_steps(c) = nan;
        d.targets(c) = nan;
      }
    }
    pois::Rng rng = pois::Rng::derive(7, f, 0, 11);
    pois::fit_value_function(critic, sums, d.batch, d.time_steps, d.targets, rng);
  }
  return critic.state();
}

void expect_same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  std::size_t differ = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) ++differ;
  EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << a.size() << " state entries differ";
}

void expect_identical_for_any_ranks(const Factory& make) {
  const std::vector<Data> data = {make_data(100, 1), make_data(100, 2, 3.0)};
  const auto alone = make();
  const Eigen::VectorXd one = fit_twice(*alone, data, nullptr, false);
  for (const int ranks : {1, 2, 3, 64}) {
    RankChain chain(ranks);
    std::vector<Eigen::VectorXd> states(static_cast<std::size_t>(ranks));
    std::vector<std::string> errors(static_cast<std::size_t>(ranks));
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        try {
          SimulatedRank rank(r, ranks, chain);
          const auto critic = make();
          states[static_cast<std::size_t>(r)] = fit_twice(*critic, data, &rank, true);
        } catch (const std::exception& e) {
          errors[static_cast<std::size_t>(r)] = e.what();
        }
      });
    for (auto& t : threads) t.join();
    for (int r = 0; r < ranks; ++r) {
      ASSERT_EQ(errors[static_cast<std::size_t>(r)], "") << "rank " << r << " of " << ranks;
      expect_same_bits(one, states[static_cast<std::size_t>(r)],
                       "rank " + std::to_string(r) + " of " + std::to_string(ranks));
    }
  }
}

TEST(ValueFit, LinearFeatureIsBitIdenticalForAnyNumberOfRanks) {
  expect_identical_for_any_ranks(linear_feature());
}

TEST(ValueFit, MlpIsBitIdenticalForAnyNumberOfRanks) {
  expect_identical_for_any_ranks(mlp());
}

// rllab's features written out independently, and the ridge solve on the whole batch.
TEST(ValueFit, LinearFeatureEqualsTheWholeBatchRidgeSolve) {
  const Data d = make_data(100, 3);
  const auto critic = linear_feature()();
  pois::BlockSums sums;
  sums.set_layout(d.batch, nullptr);
  pois::Rng rng(1);
  pois::fit_value_function(*critic, sums, d.batch, d.time_steps, d.targets, rng);

  const Eigen::Index t = d.targets.size(), n = 2 * obs_dim + 4;
  Eigen::MatrixXd f(n, t);
  for (Eigen::Index k = 0; k < t; ++k) {
    const Eigen::VectorXd o = d.batch.observations.col(k).cwiseMax(-10.0).cwiseMin(10.0);
    const double u = d.time_steps(k) / 100.0;
    f.col(k) << o, o.cwiseAbs2(), u, u * u, u * u * u, 1.0;
  }
  const Eigen::MatrixXd a = f * f.transpose() + 1e-5 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd direct = a.llt().solve(f * d.targets);
  const Eigen::VectorXd fitted = critic->state();
  EXPECT_LT((fitted - direct).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + direct.cwiseAbs().maxCoeff()))
      << fitted.transpose() << "\nvs\n"
      << direct.transpose();
  // Predictions block by block equal the critic's on the whole batch.
  Eigen::VectorXd by_block, whole(t);
  pois::predict_values(*critic, sums, d.batch, d.time_steps, by_block);
  critic->predict(d.batch.observations, d.time_steps, whole);
  EXPECT_EQ(by_block, whole);
}

TEST(ValueFit, MlpLossFallsOverFits) {
  const auto critic = mlp(10)();
  const Data test = make_data(30, 100);
  pois::BlockSums sums;
  const auto mse = [&] {
    Eigen::VectorXd values;
    sums.set_layout(test.batch, nullptr);
    pois::predict_values(*critic, sums, test.batch, test.time_steps, values);
    return (values - test.targets).squaredNorm() / static_cast<double>(test.targets.size());
  };
  const double variance = (test.targets.array() - test.targets.mean()).square().mean();
  EXPECT_GT(mse(), variance);  // V = 0 before the first fit; targets have mean about 3
  std::vector<double> losses;
  for (std::uint32_t i = 0; i < 8; ++i) {
    const Data d = make_data(100, 10 + i);
    sums.set_layout(d.batch, nullptr);
    pois::Rng rng(20 + i);
    pois::fit_value_function(*critic, sums, d.batch, d.time_steps, d.targets, rng);
    losses.push_back(mse());
  }
  EXPECT_LT(losses.back(), 0.5 * losses.front());
  EXPECT_LT(losses.back(), 0.25 * variance);
}

// A critic wrapper recording which columns each add_partial call saw: the data's first
// observation row holds the column's index.
class RecordingCritic final : public pois::ValueFunction {
 public:
  RecordingCritic(pois::ValueFunction& inner, const pois::BlockSums& sums) : inner_(inner), sums_(sums) {}
  void begin_fit(Eigen::Index columns, pois::Rng& rng) override { inner_.begin_fit(columns, rng); }
  bool next_round(pois::FitRound& round) override {
    const bool more = inner_.next_round(round);
    round_ = round;
    seen_.clear();
    return more;
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    ++calls;
    std::vector<Eigen::Index> columns;
    for (Eigen::Index k = 0; k < observations.cols(); ++k)
      columns.push_back(static_cast<Eigen::Index>(observations(0, k)));
    const std::size_t block = sums_.block_of(columns.front());
    for (const Eigen::Index c : columns)
      if (sums_.block_of(c) != block) ++calls_across_blocks;
    std::vector<Eigen::Index> expected;
    if (round_.all_columns) {
      for (Eigen::Index c = sums_.block_begin(block); c < sums_.block_begin(block + 1); ++c)
        expected.push_back(c);
    } else {
      for (const Eigen::Index c : round_.columns)
        if (sums_.block_of(c) == block) expected.push_back(c);
    }
    if (columns != expected) ++calls_not_the_blocks_members;
    seen_.insert(seen_.end(), columns.begin(), columns.end());
    inner_.add_partial(observations, time_steps, targets, out);
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override {
    const std::size_t expected =
        round_.all_columns ? static_cast<std::size_t>(sums_.end_column()) : round_.columns.size();
    if (seen_.size() != expected) ++rounds_missing_columns;
    inner_.finish_round(sum);
  }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& observations,
               const Eigen::Ref<const Eigen::VectorXd>& t, Eigen::Ref<Eigen::VectorXd> values) override {
    inner_.predict(observations, t, values);
  }
  Eigen::VectorXd state() const override { return inner_.state(); }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& s) override { inner_.restore(s); }

  int calls = 0, calls_across_blocks = 0, calls_not_the_blocks_members = 0, rounds_missing_columns = 0;

 private:
  pois::ValueFunction& inner_;
  const pois::BlockSums& sums_;
  pois::FitRound round_;
  std::vector<Eigen::Index> seen_;
};

TEST(ValueFit, EachPartialSeesOneBlocksMembersInTheRoundsOrder) {
  Data d = make_data(100, 4);
  for (Eigen::Index c = 0; c < d.targets.size(); ++c) d.batch.observations(0, c) = static_cast<double>(c);
  pois::BlockSums sums;
  sums.set_layout(d.batch, nullptr);
  for (const Factory& make : {linear_feature(), mlp()}) {
    const auto inner = make();
    RecordingCritic critic(*inner, sums);
    pois::Rng rng(5);
    pois::fit_value_function(critic, sums, d.batch, d.time_steps, d.targets, rng);
    EXPECT_GT(critic.calls, 0);
    EXPECT_EQ(critic.calls_across_blocks, 0);
    EXPECT_EQ(critic.calls_not_the_blocks_members, 0);
    EXPECT_EQ(critic.rounds_missing_columns, 0);
  }
}

TEST(ValueFit, RefusesMismatchedLengths) {
  const Data d = make_data(10, 6);
  const auto critic = linear_feature()();
  pois::BlockSums sums;
  sums.set_layout(d.batch, nullptr);
  pois::Rng rng(1);
  EXPECT_THROW(pois::fit_value_function(*critic, sums, d.batch, d.time_steps.head(3), d.targets, rng),
               std::invalid_argument);
  Eigen::VectorXd values;
  EXPECT_THROW(pois::predict_values(*critic, sums, d.batch, d.time_steps.head(3), values),
               std::invalid_argument);
}

}  // namespace
