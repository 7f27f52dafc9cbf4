#include "algorithms/shared/advantages.hpp"

#include <cmath>

#include "algorithms/shared/block_sums.hpp"
#include "algorithms/shared/random_streams.hpp"
#include "algorithms/shared/value_fit.hpp"

namespace pois {

void episode_time_steps(const Batch& batch, Eigen::VectorXd& out) {
  out.resize(static_cast<Eigen::Index>(batch.timesteps()));
  for (std::size_t i = 0; i < batch.episodes(); ++i)
    for (std::size_t k = batch.offsets[i]; k < batch.offsets[i + 1]; ++k)
      out(static_cast<Eigen::Index>(k)) = static_cast<double>(k - batch.offsets[i]);
}

void returns_to_go(const Batch& batch, double gamma, Eigen::VectorXd& out) {
  out.resize(static_cast<Eigen::Index>(batch.timesteps()));
  for (std::size_t i = 0; i < batch.episodes(); ++i) {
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
  out.resize(static_cast<Eigen::Index>(batch.timesteps()));
  for (std::size_t i = 0; i < batch.episodes(); ++i) {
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

void standardize(Eigen::VectorXd& x) {
  if (x.size() == 0) return;
  const double mean = x.mean();
  const double std = std::sqrt((x.array() - mean).square().mean());
  x = (x.array() - mean) / (std + 1e-8);
}

void critic_advantages(ValueFunction& critic, const Batch& batch, double gamma, double lambda, bool normalize,
                       std::uint64_t seed, std::uint64_t iteration, CriticBuffers& out) {
  episode_time_steps(batch, out.time_steps);
  BlockSums sums;
  sums.set_layout(batch, nullptr);
  predict_values(critic, sums, batch, out.time_steps, out.values);
  generalized_advantages(batch, out.values, gamma, lambda, out.advantages);
  if (normalize) standardize(out.advantages);
  returns_to_go(batch, gamma, out.targets);
  Rng rng = Rng::derive(seed, iteration, 0, critic_stream);
  fit_value_function(critic, sums, batch, out.time_steps, out.targets, rng);
}

}  // namespace pois
