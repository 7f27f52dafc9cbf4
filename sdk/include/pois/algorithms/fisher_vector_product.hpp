// Fisher-vector products of a diagonal-gaussian action policy over a batch's states,
// without ever forming the Fisher matrix (TRPO's natural gradient):
//
//   F v = (1/T) sum_t J_t^T M_t J_t v + damping v,
//
// J_t = d dist_t / d theta (the policy's map to [mean; log std] at state t) and
// M_t = diag(exp(-2 log std), 2) the Gaussian's Fisher information in those coordinates,
// i.e. the Hessian at theta' = theta of the mean KL(pi_theta || pi_theta') that the
// gaussian plugin's `kl` divergence computes. J_t v comes from a central difference of two
// forward passes (exact for policies linear in theta, O(h^2) otherwise), J_t^T (.) from
// one backward pass: two forwards and one backward per product, O(T P) memory.
#pragma once

#include <Eigen/Core>

#include "pois/algorithms/parallel_policy.hpp"
#include "pois/component.hpp"  // POIS_API

namespace pois {

class POIS_API GaussianFisherProduct {
 public:
  explicit GaussianFisherProduct(ParallelPolicy& policy) : policy_(policy) {}

  // Fixes theta, the states and the distributions at theta (2A x T); they must outlive
  // the products. Only columns [first_column, end_column) are read (end_column < 0: to
  // the end): a distributed run's own columns, those the policy's layout covers
  // (ParallelPolicy::set_layout), whose backward pass then sums F v over every rank.
  void prepare(const Eigen::VectorXd& theta, const Eigen::MatrixXd& observations,
               const Eigen::MatrixXd& distribution, Eigen::Index first_column = 0,
               Eigen::Index end_column = -1);
  void product(const Eigen::VectorXd& v, double damping, Eigen::VectorXd& out);

 private:
  ParallelPolicy& policy_;
  Eigen::VectorXd theta_, shifted_;
  const Eigen::MatrixXd* observations_ = nullptr;
  const Eigen::MatrixXd* distribution_ = nullptr;
  Eigen::Index first_ = 0, end_ = 0;
  Eigen::MatrixXd plus_, minus_;
};

}  // namespace pois
