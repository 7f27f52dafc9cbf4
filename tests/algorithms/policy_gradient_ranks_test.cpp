// REINFORCE / G(PO)MDP from block sums: every estimator and baseline equals a direct
// computation of the documented formulas (leave-one-out sums taken over the other
// episodes, no subtraction) to rounding, also with one episode's scores dominating the
// batch; and K simulated ranks (threads), each holding only its blocks' steps (the others
// NaN), get the one-process estimate's bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <pois/gaussian.hpp>
#include "pois/batch_layout.hpp"
#include "reinforce.hpp"

#include "linear_controller.hpp"
#include "toy_problems.hpp"

namespace {

constexpr double gamma_ = 0.97;

pois::gaussian_plugin::LinearPolicy make_policy() {
  pois::Params p = pois::testing::linear_policy_params(false);
  p.set("clip", 1e6);
  return pois::gaussian_plugin::LinearPolicy(p, pois::testing::spaces(2, 1));
}

// A 2-D linear system under a = K s + sigma eps, episodes of 1 to 12 steps (so G(PO)MDP
// pads the ended ones); `outlier` >= 0 scales that episode's states by 1e3.
pois::Batch batch(const Eigen::VectorXd& theta, int n, std::uint64_t seed, int outlier = -1) {
  pois::Rng rng = pois::Rng::derive(seed, 0, 0, 1);
  pois::Batch b;
  b.offsets = {0};
  std::vector<double> obs, act, rew;
  b.returns.resize(n);
  for (int i = 0; i < n; ++i) {
    const int length = 1 + static_cast<int>(rng.uniform(0.0, 12.0));
    Eigen::Vector2d s(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
    if (i == outlier) s *= 1e3;
    double ret = 0.0, discount = 1.0;
    for (int t = 0; t < length; ++t, discount *= gamma_) {
      const double a = theta(0) * s(0) + theta(1) * s(1) + std::exp(theta(2)) * rng.normal();
      const double r = -(s.squaredNorm() + a * a);
      obs.insert(obs.end(), {s(0), s(1)});
      act.push_back(a);
      rew.push_back(r);
      ret += discount * r;
      s = Eigen::Vector2d(s(0) + 0.1 * s(1), s(1) + a);
    }
    b.offsets.push_back(b.offsets.back() + static_cast<std::size_t>(length));
    b.returns(i) = ret;
  }
  const auto t = static_cast<Eigen::Index>(act.size());
  b.observations = Eigen::Map<Eigen::MatrixXd>(obs.data(), 2, t);
  b.actions = Eigen::Map<Eigen::MatrixXd>(act.data(), 1, t);
  b.rewards = Eigen::Map<Eigen::VectorXd>(rew.data(), t);
  b.undiscounted_returns = b.returns;
  b.terminated.assign(static_cast<std::size_t>(n), 0);
  return b;
}

// The formulas of reinforce.hpp, computed directly.
Eigen::VectorXd reference(pois::ActionPolicy& policy, pois::GradientEstimator estimator,
                          pois::BaselineKind kind, const Eigen::VectorXd& theta, const pois::Batch& b,
                          const Eigen::VectorXd& values) {
  const Eigen::Index p = theta.size(), t_total = static_cast<Eigen::Index>(b.timesteps());
  const auto n = static_cast<Eigen::Index>(b.episodes());
  Eigen::MatrixXd dist(2, t_total), s = Eigen::MatrixXd::Zero(p, t_total);
  policy.forward(theta, b.observations, dist);
  for (Eigen::Index c = 0; c < t_total; ++c) {
    Eigen::MatrixXd up = Eigen::MatrixXd::Zero(2, 1);
    pois::gaussian::add_log_density_gradient(dist.col(c).data(), b.actions.col(c).data(), 1, 1.0, up.data());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
    policy.backward(theta, b.observations.col(c), up, g);
    s.col(c) = g;
  }
  const auto first = [&](Eigen::Index i) {
    return static_cast<Eigen::Index>(b.offsets[static_cast<std::size_t>(i)]);
  };
  const auto length = [&](Eigen::Index i) {
    return static_cast<Eigen::Index>(b.length(static_cast<std::size_t>(i)));
  };
  // b_j for x_i of (x, y): sum_{k != i} x_kj^2 y_k / sum_{k != i} x_kj^2, or the others' mean of y.
  const auto baseline = [&](const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Eigen::Index i,
                            Eigen::Index j) {
    if (n == 1 || kind == pois::BaselineKind::none) return 0.0;
    double num = 0.0, den = 0.0;
    for (Eigen::Index k = 0; k < n; ++k)
      if (k != i) {
        num += kind == pois::BaselineKind::mean ? y(k) : x(j, k) * x(j, k) * y(k);
        den += kind == pois::BaselineKind::mean ? 1.0 : x(j, k) * x(j, k);
      }
    return den > 0.0 ? num / den : 0.0;
  };
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  if (kind == pois::BaselineKind::value) {
    Eigen::VectorXd to_go(t_total);
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = 0.0;
      for (Eigen::Index c = first(i) + length(i) - 1; c >= first(i); --c)
        to_go(c) = acc = b.rewards(c) + gamma_ * acc;
      double discount = 1.0;
      for (Eigen::Index c = first(i); c < first(i) + length(i); ++c, discount *= gamma_)
        g += (estimator == pois::GradientEstimator::gpomdp ? discount * (to_go(c) - values(c))
                                                           : b.returns(i) - values(first(i))) *
             s.col(c);
    }
    return g / static_cast<double>(n);
  }
  if (estimator == pois::GradientEstimator::reinforce) {
    Eigen::MatrixXd total(p, n);
    for (Eigen::Index i = 0; i < n; ++i) total.col(i) = s.middleCols(first(i), length(i)).rowwise().sum();
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < p; ++j)
        g(j) += total(j, i) * (b.returns(i) - baseline(total, b.returns, i, j));
    return g / static_cast<double>(n);
  }
  Eigen::Index longest = 0;
  for (Eigen::Index i = 0; i < n; ++i) longest = std::max(longest, length(i));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(p, n);
  Eigen::VectorXd r(n);
  double discount = 1.0;
  for (Eigen::Index t = 0; t < longest; ++t, discount *= gamma_) {
    for (Eigen::Index i = 0; i < n; ++i) {
      r(i) = t < length(i) ? discount * b.rewards(first(i) + t) : 0.0;
      if (t < length(i)) c.col(i) += s.col(first(i) + t);
    }
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < p; ++j) g(j) += c(j, i) * (r(i) - baseline(c, r, i, j));
  }
  return g / static_cast<double>(n);
}

struct Case {
  pois::GradientEstimator estimator;
  pois::BaselineKind baseline;
};
const Case cases[] = {{pois::GradientEstimator::reinforce, pois::BaselineKind::optimal},
                      {pois::GradientEstimator::reinforce, pois::BaselineKind::mean},
                      {pois::GradientEstimator::reinforce, pois::BaselineKind::none},
                      {pois::GradientEstimator::reinforce, pois::BaselineKind::value},
                      {pois::GradientEstimator::gpomdp, pois::BaselineKind::optimal},
                      {pois::GradientEstimator::gpomdp, pois::BaselineKind::mean},
                      {pois::GradientEstimator::gpomdp, pois::BaselineKind::none},
                      {pois::GradientEstimator::gpomdp, pois::BaselineKind::value}};

std::string name(const Case& c) {
  return std::string(c.estimator == pois::GradientEstimator::gpomdp ? "gpomdp" : "reinforce") +
         ", baseline " + std::to_string(static_cast<int>(c.baseline));
}

Eigen::VectorXd values_of(const pois::Batch& b) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(b.timesteps()));
  for (Eigen::Index c = 0; c < v.size(); ++c) v(c) = -5.0 + 0.1 * static_cast<double>(c % 17);
  return v;
}

TEST(PolicyGradientBlocks, EqualTheDirectLeaveOneOutFormulas) {
  pois::gaussian_plugin::LinearPolicy policy = make_policy(), check = make_policy();
  const Eigen::VectorXd theta = Eigen::Vector3d(-0.3, -0.5, std::log(0.7));
  for (const Case& c : cases)
    for (const int n : {1, 2, 7, 50, 130})
      for (const int outlier : {-1, 0, n / 2}) {
        if (outlier >= n) continue;
        SCOPED_TRACE(name(c) + ", N " + std::to_string(n) + ", outlier " + std::to_string(outlier));
        const pois::Batch b = batch(theta, n, 3 + static_cast<std::uint64_t>(n), outlier);
        const Eigen::VectorXd values = values_of(b);
        pois::PolicyGradientEstimator estimator(policy, {c.estimator, c.baseline}, gamma_);
        Eigen::VectorXd g;
        estimator.estimate(theta, b, &values, g);
        const Eigen::VectorXd exact = reference(check, c.estimator, c.baseline, theta, b, values);
        ASSERT_TRUE(g.allFinite());
        // Totals minus the episode's own term would lose digits in proportion to the
        // term's share of the sum (the outlier's, up to 1e12 here: errors up to 1e-8 of
        // max |g|); the dominating term's sum of the others keeps every case at rounding.
        const double tolerance = 1e-13 * exact.cwiseAbs().maxCoeff();
        EXPECT_LE((g - exact).cwiseAbs().maxCoeff(), tolerance)
            << g.transpose() << " vs " << exact.transpose();
      }
}

// Ranks as threads: ordered_sum adds each rank's partials to a shared chain in rank order
// and hands every rank the result, like the MPI chain.
class ThreadRanks {
 public:
  explicit ThreadRanks(int size) : size_(size) {}
  int size() const { return size_; }
  void ordered_sum(int rank, std::uint64_t round, const double* partials, std::size_t n, std::size_t count,
                   double* acc) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return round_ == round && turn_ == rank; });
    if (rank == 0) chain_.assign(acc, acc + n);
    for (std::size_t j = 0; j < count; ++j)
      for (std::size_t i = 0; i < n; ++i) chain_[i] += partials[j * n + i];
    ++turn_;
    changed_.notify_all();
    changed_.wait(lock, [&] { return turn_ == size_; });
    std::copy(chain_.begin(), chain_.end(), acc);
    if (++read_ == size_) {
      turn_ = read_ = 0;
      ++round_;
      changed_.notify_all();
    }
  }

 private:
  int size_, turn_ = 0, read_ = 0;
  std::uint64_t round_ = 0;
  std::vector<double> chain_;
  std::mutex mutex_;
  std::condition_variable changed_;
};

class ThreadRank final : public pois::Communicator {
 public:
  ThreadRank(ThreadRanks& ranks, int rank) : ranks_(ranks), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return ranks_.size(); }
  std::vector<std::string> all_gather(const std::string&) override {
    throw std::logic_error("not simulated");
  }
  void all_gather(const std::vector<double>&, std::vector<double>&, std::vector<std::size_t>&) override {
    throw std::logic_error("not simulated");
  }
  void broadcast(std::string&, int) override { throw std::logic_error("not simulated"); }
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override {
    ranks_.ordered_sum(rank_, rounds_++, partials, n, count, acc);
  }

 private:
  ThreadRanks& ranks_;
  int rank_;
  std::uint64_t rounds_ = 0;
};

// Rank r's view of the batch: its episodes' steps, NaN elsewhere.
pois::Batch local_view(const pois::Batch& b, const pois::BatchLayout& mine) {
  pois::Batch local = b;
  local.local_first = mine.first_episode;
  local.local_last = mine.last_episode;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < b.episodes(); ++i) {
    if (i >= mine.first_episode && i < mine.last_episode) continue;
    const auto first = static_cast<Eigen::Index>(b.offsets[i]), len = static_cast<Eigen::Index>(b.length(i));
    local.observations.middleCols(first, len).setConstant(nan);
    local.actions.middleCols(first, len).setConstant(nan);
    local.rewards.segment(first, len).setConstant(nan);
  }
  return local;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

TEST(PolicyGradientBlocks, RanksHoldingOnlyTheirStepsGetTheOneProcessBits) {
  const Eigen::VectorXd theta = Eigen::Vector3d(-0.3, -0.5, std::log(0.7));
  for (const int n : {3, 50, 130}) {
    const pois::Batch b = batch(theta, n, 11 + static_cast<std::uint64_t>(n));
    const Eigen::VectorXd values = values_of(b);
    for (const Case& c : cases) {
      pois::gaussian_plugin::LinearPolicy policy = make_policy();
      pois::PolicyGradientEstimator one(policy, {c.estimator, c.baseline}, gamma_);
      Eigen::VectorXd expected;
      one.estimate(theta, b, &values, expected);
      for (const int k : {1, 2, 3, 5}) {
        SCOPED_TRACE(name(c) + ", N " + std::to_string(n) + ", " + std::to_string(k) + " ranks");
        ThreadRanks ranks(k);
        std::vector<Eigen::VectorXd> got(static_cast<std::size_t>(k));
        std::vector<std::thread> threads;
        for (int r = 0; r < k; ++r)
          threads.emplace_back([&, r] {
            const pois::Batch local = local_view(b, pois::batch_layout(b.episodes(), r, k));
            Eigen::VectorXd v = values;
            for (Eigen::Index col = 0; col < v.size(); ++col)
              if (std::isnan(local.rewards(col))) v(col) = local.rewards(col);
            pois::gaussian_plugin::LinearPolicy own = make_policy();
            ThreadRank rank(ranks, r);
            pois::PolicyGradientEstimator estimator(own, {c.estimator, c.baseline}, gamma_);
            estimator.set_communicator(&rank);
            estimator.estimate(theta, local, &v, got[static_cast<std::size_t>(r)]);
          });
        for (auto& t : threads) t.join();
        for (int r = 0; r < k; ++r)
          for (Eigen::Index j = 0; j < expected.size(); ++j)
            EXPECT_EQ(bits(got[static_cast<std::size_t>(r)](j)), bits(expected(j)))
                << "rank " << r << ", entry " << j;
      }
    }
  }
}

}  // namespace
