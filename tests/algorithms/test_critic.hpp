// A small value function for algorithm tests without the critics plugin: V(s, t) =
// w^T [s; t; 1] fitted by least squares (with a tiny ridge), state = w.
#pragma once

#include <Eigen/Dense>
#include <pois/value_function.hpp>

namespace pois::testing {

class LeastSquaresCritic final : public ValueFunction {
 public:
  explicit LeastSquaresCritic(Eigen::Index obs_dim) : w_(Eigen::VectorXd::Zero(obs_dim + 2)) {}
  void fit(const Eigen::Ref<const Eigen::MatrixXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& t,
           const Eigen::Ref<const Eigen::VectorXd>& targets, Rng&) override {
    const Eigen::MatrixXd x = features(obs, t);
    const Eigen::MatrixXd a = x * x.transpose() + 1e-8 * Eigen::MatrixXd::Identity(x.rows(), x.rows());
    w_ = a.ldlt().solve(x * targets);
    ++fits;
  }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& t,
               Eigen::Ref<Eigen::VectorXd> values) override {
    values = features(obs, t).transpose() * w_;
  }
  Eigen::VectorXd state() const override { return w_; }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& s) override { w_ = s; }
  int fits = 0;

 private:
  Eigen::MatrixXd features(const Eigen::Ref<const Eigen::MatrixXd>& obs,
                           const Eigen::Ref<const Eigen::VectorXd>& t) const {
    Eigen::MatrixXd x(obs.rows() + 2, obs.cols());
    x.topRows(obs.rows()) = obs;
    x.row(obs.rows()) = t.transpose();
    x.row(obs.rows() + 1).setOnes();
    return x;
  }
  Eigen::VectorXd w_;
};

}  // namespace pois::testing
