// Exact divergences between two members of a distribution family.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "pois/component.hpp"

namespace pois {

class POIS_INTERFACE Divergence : public Component {
 public:
  virtual std::string_view family() const = 0;
  // Renyi order alpha (1 for KL). The POIS bounds need alpha = 2: d_2 = exp(D_2).
  virtual double order() const = 0;
  // values(t) = D(P_t || Q_t) for the columns of p (target) and q (behavioural), in the
  // family's distribution-parameter layout. +inf (never NaN) where it diverges.
  virtual void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p,
                        const Eigen::Ref<const Eigen::MatrixXd>& q,
                        Eigen::Ref<Eigen::VectorXd> values) const = 0;
  // As evaluate, and grad_p.col(t) = dD_t / dp_t (unspecified where D_t is +inf).
  virtual void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                                      const Eigen::Ref<const Eigen::MatrixXd>& q,
                                      Eigen::Ref<Eigen::VectorXd> values,
                                      Eigen::Ref<Eigen::MatrixXd> grad_p) const = 0;
};

}  // namespace pois
