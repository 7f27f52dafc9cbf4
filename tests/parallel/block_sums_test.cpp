// BlockSums gives the same bits for any number of ranks (simulated here by running each
// rank's share in rank order into the shared accumulator, as the MPI chain does), equals
// the plain sum to rounding, and refuses columns outside the batch.
#include "pois/algorithms/block_sums.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

// Rank `rank` of `size`: ordered_sum adds this rank's partials to the accumulator the
// previous ranks left in `chain` (the ranks run one after the other).
class SimulatedRank final : public pois::Communicator {
 public:
  SimulatedRank(int rank, int size, Eigen::VectorXd& chain) : rank_(rank), size_(size), chain_(chain) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> all_gather(const std::string& local) override { return {local}; }
  void all_gather(const std::vector<double>&, std::vector<double>&, std::vector<std::size_t>&) override {
    throw std::logic_error("not simulated");
  }
  void broadcast(std::string&, int) override {}
  void ordered_sum(const double* partials, std::size_t n, std::size_t count, double* acc) override {
    for (std::size_t j = 0; j < count; ++j)
      for (std::size_t i = 0; i < n; ++i) chain_(static_cast<Eigen::Index>(i)) += partials[j * n + i];
    for (std::size_t i = 0; i < n; ++i) acc[i] = chain_(static_cast<Eigen::Index>(i));
  }

 private:
  int rank_, size_;
  Eigen::VectorXd& chain_;
};

pois::Batch make_batch(std::size_t episodes, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> length(0, 40);  // empty episodes too
  pois::Batch b;
  b.offsets = {0};
  for (std::size_t i = 0; i < episodes; ++i) b.offsets.push_back(b.offsets.back() + length(gen));
  std::normal_distribution<double> value(0.0, 1e3);
  b.observations.resize(3, static_cast<Eigen::Index>(b.offsets.back()));
  for (Eigen::Index k = 0; k < b.observations.size(); ++k) b.observations.data()[k] = value(gen);
  return b;
}

std::vector<Eigen::Index> minibatch(const pois::Batch& b, std::size_t size, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<Eigen::Index> column(0, static_cast<Eigen::Index>(b.timesteps()) - 1);
  std::vector<Eigen::Index> out(size);
  for (auto& c : out) c = column(gen);
  return out;
}

void expect_same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int ranks) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a(i)), std::bit_cast<std::uint64_t>(b(i)))
        << "entry " << i << " with " << ranks << " ranks";
}

// The two kinds of sum, over `ranks` simulated ranks (0: one process, no communicator).
Eigen::VectorXd sums(const pois::Batch& b, const std::vector<Eigen::Index>& list, int ranks) {
  const auto range = [&b](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
    out.head(3) += b.observations.middleCols(first, count).rowwise().sum();
  };
  const auto listed = [&b](std::span<const Eigen::Index> columns, Eigen::Ref<Eigen::VectorXd> out) {
    for (const Eigen::Index c : columns)
      out.tail(3) += b.observations.col(c).cwiseProduct(b.observations.col(c));
  };
  Eigen::VectorXd all = Eigen::VectorXd::Zero(6), chain_all = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd over = Eigen::VectorXd::Zero(6), chain_over = Eigen::VectorXd::Zero(6);
  pois::BlockSums s;
  if (ranks == 0) {
    s.set_layout(b, nullptr);
    s.sum_all(6, range, all);
    s.sum_over(list, 6, listed, over);
    return all + over;
  }
  for (int r = 0; r < ranks; ++r) {
    SimulatedRank rank_all(r, ranks, chain_all), rank_over(r, ranks, chain_over);
    s.set_layout(b, &rank_all);
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(6);
    s.sum_all(6, range, acc);
    s.set_layout(b, &rank_over);
    s.sum_over(list, 6, listed, acc);  // acc is overwritten by the chain's value
  }
  return chain_all + chain_over;
}

TEST(BlockSums, SameBitsForAnyNumberOfRanks) {
  for (const std::size_t episodes : {1u, 7u, 64u, 100u, 250u}) {
    const pois::Batch b = make_batch(episodes, 11 + static_cast<std::uint32_t>(episodes));
    if (b.timesteps() == 0) continue;
    const std::vector<Eigen::Index> list = minibatch(b, 64, 5);
    const Eigen::VectorXd one = sums(b, list, 0);
    for (const int ranks : {1, 2, 3, 5, 64, 70}) expect_same_bits(one, sums(b, list, ranks), ranks);

    Eigen::VectorXd plain = Eigen::VectorXd::Zero(6);
    plain.head(3) = b.observations.rowwise().sum();
    for (const Eigen::Index c : list)
      plain.tail(3) += b.observations.col(c).cwiseProduct(b.observations.col(c));
    EXPECT_LT((one - plain).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + plain.cwiseAbs().maxCoeff()));
  }
}

TEST(BlockSums, ASumAfterAThrowingPartialOrARankedSumStartsFromZero) {
  // One process reuses one zeroed buffer across blocks; whatever a partial that threw, or
  // a ranked sum, left in it must not reach the next sum.
  const pois::Batch b = make_batch(100, 4);
  pois::BlockSums s;
  s.set_layout(b, nullptr);
  const auto ones = [](Eigen::Index, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
    out.array() += static_cast<double>(count);
  };
  const auto expect_counts = [&](Eigen::Index n) {
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(n);
    s.sum_all(n, ones, acc);
    EXPECT_EQ(acc, Eigen::VectorXd::Constant(n, static_cast<double>(b.timesteps()))) << n;
  };
  expect_counts(300);  // a buffer large enough for the ranked sum's 32 partials of 8 below
  expect_counts(8);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(8);
  EXPECT_THROW(s.sum_all(
                   8,
                   [](Eigen::Index, Eigen::Index, Eigen::Ref<Eigen::VectorXd> out) {
                     out.setConstant(7.0);
                     throw std::runtime_error("partial failed");
                   },
                   acc),
               std::runtime_error);
  expect_counts(4);
  expect_counts(8);

  Eigen::VectorXd chain = Eigen::VectorXd::Zero(8);
  SimulatedRank rank(0, 2, chain);
  s.set_layout(b, &rank);
  acc.setZero();
  s.sum_all(8, ones, acc);
  s.set_layout(b, nullptr);
  expect_counts(8);
}

TEST(BlockSums, PartialsSeeOneBlockInListOrder) {
  const pois::Batch b = make_batch(100, 3);
  pois::BlockSums s;
  s.set_layout(b, nullptr);
  const std::vector<Eigen::Index> list = minibatch(b, 200, 9);
  std::size_t seen = 0;
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(1);
  s.sum_over(
      list, 1,
      [&](std::span<const Eigen::Index> columns, Eigen::Ref<Eigen::VectorXd>) {
        ASSERT_FALSE(columns.empty());
        const std::size_t block = s.block_of(columns.front());
        std::vector<Eigen::Index> expected;
        for (const Eigen::Index c : list)
          if (s.block_of(c) == block) expected.push_back(c);
        EXPECT_EQ(std::vector<Eigen::Index>(columns.begin(), columns.end()), expected);
        seen += columns.size();
      },
      acc);
  EXPECT_EQ(seen, list.size());
  s.sum_all(
      1,
      [&](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd>) {
        EXPECT_GT(count, 0);
        EXPECT_EQ(s.block_of(first), s.block_of(first + count - 1));
      },
      acc);
  EXPECT_THROW(s.block_of(static_cast<Eigen::Index>(b.timesteps())), std::out_of_range);
  EXPECT_THROW(s.block_of(-1), std::out_of_range);
}

}  // namespace
