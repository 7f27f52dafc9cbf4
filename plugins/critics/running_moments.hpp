// Running mean and variance of a stream of vectors, batch by batch (Chan et al.'s
// pairwise combination), for the normalisation of the MLP critic's inputs and targets.
#pragma once

#include <Eigen/Core>

namespace pois::critics_plugin {

// Starts from a prior of weight `prior_count` with mean 0 and variance 1, as OpenAI
// baselines' RunningMeanStd (ppo1: sum 0, sum of squares 1e-2, count 1e-2), so the first
// batch dominates at once and the statistics are defined before any data.
class RunningMoments {
 public:
  RunningMoments() = default;
  RunningMoments(Eigen::Index dim, double prior_count);

  // Adds the columns of `samples` (dim x n).
  void add(const Eigen::Ref<const Eigen::MatrixXd>& samples);
  // Adds a batch of n > 0 samples given by its mean and (biased, 1/n) variance.
  void add(double n, const Eigen::Ref<const Eigen::VectorXd>& batch_mean,
           const Eigen::Ref<const Eigen::VectorXd>& batch_variance);
  Eigen::Index dim() const { return mean_.size(); }
  double count() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& variance() const { return variance_; }

  // Flat layout for state(): [count; mean; variance] (2 dim + 1 numbers).
  Eigen::Index state_size() const { return 2 * dim() + 1; }
  void write(double* out) const;
  void read(const double* in);

 private:
  double count_ = 0.0;
  Eigen::VectorXd mean_, variance_;
  Eigen::VectorXd batch_mean_, batch_variance_;  // scratch
};

}  // namespace pois::critics_plugin
