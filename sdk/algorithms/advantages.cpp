#include "pois/algorithms/advantages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pois/algorithms/block_sums.hpp"
#include "pois/algorithms/random_streams.hpp"
#include "pois/algorithms/value_fit.hpp"

namespace pois {

namespace {

// out resized to the batch's columns, NaN outside this process's episodes.
void resize_local(const Batch& batch, Eigen::VectorXd& out) {
  const auto t = static_cast<Eigen::Index>(batch.timesteps());
  out.resize(t);
  if (batch.offsets.empty()) return;
  const auto first = static_cast<Eigen::Index>(batch.offsets[std::min(batch.local_first, batch.episodes())]);
  const auto end = static_cast<Eigen::Index>(batch.offsets[batch.local_end()]);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  out.head(first).setConstant(nan);
  out.tail(t - end).setConstant(nan);
}

}  // namespace

void episode_time_steps(const Batch& batch, Eigen::VectorXd& out) {
  resize_local(batch, out);
  for (std::size_t i = batch.local_first; i < batch.local_end(); ++i)
    for (std::size_t k = batch.offsets[i]; k < batch.offsets[i + 1]; ++k)
      out(static_cast<Eigen::Index>(k)) = static_cast<double>(k - batch.offsets[i]);
}

void returns_to_go(const Batch& batch, double gamma, Eigen::VectorXd& out) {
  resize_local(batch, out);
  for (std::size_t i = batch.local_first; i < batch.local_end(); ++i) {
    double g = 0.0;
    for (std::size_t k = batch.offsets[i + 1]; k-- > batch.offsets[i];) {
      const auto c = static_cast<Eigen::Index>(k);
      g = batch.rewards(c) + gamma * g;
      out(c) = g;
    }
  }
}

void generalized_advantages(const Batch& batch, const Eigen::VectorXd& values, double gamma, double lambda,
                            Eigen::VectorXd& out) {
  resize_local(batch, out);
  for (std::size_t i = batch.local_first; i < batch.local_end(); ++i) {
    double a = 0.0, next_value = 0.0;
    for (std::size_t k = batch.offsets[i + 1]; k-- > batch.offsets[i];) {
      const auto c = static_cast<Eigen::Index>(k);
      const double delta = batch.rewards(c) + gamma * next_value - values(c);
      a = delta + gamma * lambda * a;
      out(c) = a;
      next_value = values(c);
    }
  }
}

void standardize(BlockSums& sums, Eigen::VectorXd& x) {
  if (x.size() == 0) return;
  const double t = static_cast<double>(x.size());
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(1);
  sums.sum_all(
      1,
      [&x](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        double s = 0.0;
        for (Eigen::Index c = first; c < first + count; ++c) s += x(c);
        out(0) += s;
      },
      acc);
  const double mean = acc(0) / t;
  acc.setZero();
  sums.sum_all(
      1,
      [&x, mean](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        double s = 0.0;
        for (Eigen::Index c = first; c < first + count; ++c) s += (x(c) - mean) * (x(c) - mean);
        out(0) += s;
      },
      acc);
  const double scale = 1.0 / (std::sqrt(acc(0) / t) + 1e-8);
  for (Eigen::Index c = sums.first_column(); c < sums.end_column(); ++c) x(c) = (x(c) - mean) * scale;
}

bool all_finite(BlockSums& sums, const Eigen::VectorXd& x) {
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(1);
  sums.sum_all(
      1,
      [&x](Eigen::Index first, Eigen::Index count, Eigen::Ref<Eigen::VectorXd> out) {
        out(0) += x.segment(first, count).allFinite() ? 0.0 : 1.0;
      },
      bad);
  return bad(0) == 0.0;
}

void critic_advantages(ValueFunction& critic, BlockSums& sums, const Batch& batch, double gamma,
                       double lambda, bool normalize, std::uint64_t seed, std::uint64_t iteration,
                       CriticBuffers& out) {
  episode_time_steps(batch, out.time_steps);
  predict_values(critic, sums, batch, out.time_steps, out.values);
  generalized_advantages(batch, out.values, gamma, lambda, out.advantages);
  if (normalize) standardize(sums, out.advantages);
  returns_to_go(batch, gamma, out.targets);
  Rng rng = Rng::derive(seed, iteration, 0, critic_stream);
  fit_value_function(critic, sums, batch, out.time_steps, out.targets, rng);
}

}  // namespace pois
