// A small value function for algorithm tests without the critics plugin: V(s, t) =
// w^T [s; t; 1] fitted by least squares (with a tiny ridge), state = w.
#pragma once

#include <Eigen/Dense>
#include <pois/value_function.hpp>

namespace pois::testing {

class LeastSquaresCritic final : public ValueFunction {
 public:
  explicit LeastSquaresCritic(Eigen::Index obs_dim) : w_(Eigen::VectorXd::Zero(obs_dim + 2)) {}
  // One round: the normal equations X X^T (all d x d entries) and X y.
  void begin_fit(Eigen::Index, Rng&) override {
    rounds_left_ = 1;
    ++fits;
  }
  bool next_round(FitRound& round) override {
    if (rounds_left_ == 0) return false;
    --rounds_left_;
    const Eigen::Index d = w_.size();
    round.over_all_columns(d * d + d);
    return true;
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& obs, const Eigen::Ref<const Eigen::VectorXd>& t,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    const Eigen::MatrixXd x = features(obs, t);
    const Eigen::Index d = w_.size();
    Eigen::Map<Eigen::MatrixXd>(out.data(), d, d) += x * x.transpose();
    out.tail(d) += x * targets;
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override {
    const Eigen::Index d = w_.size();
    const Eigen::MatrixXd a =
        Eigen::Map<const Eigen::MatrixXd>(sum.data(), d, d) + 1e-8 * Eigen::MatrixXd::Identity(d, d);
    w_ = a.ldlt().solve(sum.tail(d));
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
  int rounds_left_ = 0;
};

}  // namespace pois::testing
