#include "running_moments.hpp"

namespace pois::critics_plugin {

RunningMoments::RunningMoments(Eigen::Index dim, double prior_count)
    : count_(prior_count),
      mean_(Eigen::VectorXd::Zero(dim)),
      variance_(Eigen::VectorXd::Ones(dim)),
      batch_mean_(dim),
      batch_variance_(dim) {}

void RunningMoments::add(const Eigen::Ref<const Eigen::MatrixXd>& samples) {
  const Eigen::Index n = samples.cols();
  if (n == 0) return;
  const double nb = static_cast<double>(n);
  // Two passes over the batch, then the pairwise combination with the running moments.
  batch_mean_ = samples.rowwise().sum() / nb;
  batch_variance_ = (samples.colwise() - batch_mean_).array().square().rowwise().sum().matrix() / nb;
  add(nb, batch_mean_, batch_variance_);
}

void RunningMoments::add(double n, const Eigen::Ref<const Eigen::VectorXd>& batch_mean,
                         const Eigen::Ref<const Eigen::VectorXd>& batch_variance) {
  if (n <= 0.0) return;
  const double na = count_, nb = n, total = na + nb;
  for (Eigen::Index i = 0; i < dim(); ++i) {
    const double delta = batch_mean(i) - mean_(i);
    const double m2 = variance_(i) * na + batch_variance(i) * nb + delta * delta * na * nb / total;
    mean_(i) += delta * nb / total;
    variance_(i) = m2 / total;
  }
  count_ = total;
}

void RunningMoments::write(double* out) const {
  out[0] = count_;
  Eigen::Map<Eigen::VectorXd>(out + 1, dim()) = mean_;
  Eigen::Map<Eigen::VectorXd>(out + 1 + dim(), dim()) = variance_;
}

void RunningMoments::read(const double* in) {
  count_ = in[0];
  mean_ = Eigen::Map<const Eigen::VectorXd>(in + 1, dim());
  variance_ = Eigen::Map<const Eigen::VectorXd>(in + 1 + dim(), dim());
}

}  // namespace pois::critics_plugin
