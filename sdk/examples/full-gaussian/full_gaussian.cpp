// A full-covariance Gaussian hyperpolicy nu_rho = N(mu, L L^T) over a controller's
// parameters, and the exact Renyi divergence between two such Gaussians: the
// hyperpolicy and divergence slots of p-pois (and the hyperpolicy of pgpe).
//
// A distribution family fixes the layout of the "distribution parameters" that a
// divergence compares. This file defines the family "full-gaussian" over d dimensions:
//   [mu (d); the lower triangle of L column by column (d(d+1)/2), its diagonal as log L_kk]
// The log keeps L_kk > 0 (so L L^T is positive definite) for any parameters. Here rho is
// that vector itself, so distribution() copies and distribution_backward() adds.
// The host refuses a divergence of another family in the same experiment.
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <pois/pois.hpp>

namespace {

constexpr std::string_view family_name = "full-gaussian";

Eigen::Index size_of_family(Eigen::Index d) {
  return d + d * (d + 1) / 2;
}

// The d x d lower-triangular L of a column of distribution parameters.
void unpack_factor(const double* params, Eigen::Index d, Eigen::MatrixXd& L) {
  L.setZero(d, d);
  Eigen::Index k = d;
  for (Eigen::Index c = 0; c < d; ++c)
    for (Eigen::Index r = c; r < d; ++r, ++k) L(r, c) = r == c ? std::exp(params[k]) : params[k];
}

// Adds dF/dL (a d x d matrix; only its lower triangle is read) to the factor's entries of
// a gradient column, through the log of the diagonal: dF/dlog L_kk = dF/dL_kk L_kk.
void add_factor_gradient(const Eigen::MatrixXd& dL, const Eigen::MatrixXd& L, double* gradient) {
  const Eigen::Index d = L.rows();
  Eigen::Index k = d;
  for (Eigen::Index c = 0; c < d; ++c)
    for (Eigen::Index r = c; r < d; ++r, ++k) gradient[k] += r == c ? dL(r, c) * L(r, c) : dL(r, c);
}

Eigen::Index dimension_of(Eigen::Index rows, const char* who) {
  // rows = d + d(d+1)/2 = d(d+3)/2.
  Eigen::Index d = 0;
  while (size_of_family(d) < rows) ++d;
  if (size_of_family(d) != rows)
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(rows) +
                                " rows are not d + d(d+1)/2 full-gaussian parameters");
  return d;
}

class FullGaussian final : public pois::ParameterDistribution {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema().real("initial_std", 1.0, "initial L = initial_std I").greater_than(0);
  }
  FullGaussian(const pois::Params& p, const pois::Context& c)
      : d_(static_cast<Eigen::Index>(c.parameter_dim)), initial_std_(p.real("initial_std")) {
    if (d_ == 0) throw std::invalid_argument("full-gaussian needs a parameter dimension > 0");
  }

  std::string_view family() const override { return family_name; }
  std::size_t dimension() const override { return static_cast<std::size_t>(d_); }
  std::size_t parameter_count() const override { return static_cast<std::size_t>(size_of_family(d_)); }
  std::size_t distribution_size() const override { return parameter_count(); }

  Eigen::VectorXd initial_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta0) const override {
    Eigen::VectorXd rho = Eigen::VectorXd::Zero(size_of_family(d_));
    rho.head(d_) = theta0;
    Eigen::Index k = d_;
    for (Eigen::Index c = 0; c < d_; ++c) {
      rho(k) = std::log(initial_std_);  // log L_cc, first entry of column c
      k += d_ - c;
    }
    return rho;
  }

  // theta = mu + L z, z ~ N(0, I), from the rng the host derived for this episode.
  void sample(const Eigen::Ref<const Eigen::VectorXd>& rho, pois::Rng& rng,
              Eigen::Ref<Eigen::VectorXd> theta) const override {
    unpack_factor(rho.data(), d_, L_);
    for (Eigen::Index j = 0; j < d_; ++j) z_(j) = rng.normal();
    theta = rho.head(d_) + L_.triangularView<Eigen::Lower>() * z_;
  }

  // log N(theta; mu, L L^T) = -|z|^2 / 2 - sum_k log L_kk - d/2 log(2 pi), L z = theta - mu.
  void log_density(const Eigen::Ref<const Eigen::VectorXd>& rho,
                   const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                   Eigen::Ref<Eigen::VectorXd> out) const override {
    unpack_factor(rho.data(), d_, L_);
    const double constant =
        -L_.diagonal().array().log().sum() - 0.5 * static_cast<double>(d_) * std::log(2.0 * std::numbers::pi);
    for (Eigen::Index i = 0; i < thetas.cols(); ++i) {
      z_ = thetas.col(i) - rho.head(d_);
      L_.triangularView<Eigen::Lower>().solveInPlace(z_);
      out(i) = constant - 0.5 * z_.squaredNorm();
    }
  }

  // d log N / d mu = v, d log N / d L = v z^T - diag(1 / L_kk), with v = L^-T z = Sigma^-1 (theta - mu).
  // Adds (never overwrites) sum_i coefficients(i) times that into `gradient`.
  void log_density_gradient(const Eigen::Ref<const Eigen::VectorXd>& rho,
                            const Eigen::Ref<const Eigen::MatrixXd>& thetas,
                            const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                            Eigen::Ref<Eigen::VectorXd> gradient) const override {
    unpack_factor(rho.data(), d_, L_);
    dL_.setZero(d_, d_);
    double total = 0.0;
    for (Eigen::Index i = 0; i < thetas.cols(); ++i) {
      z_ = thetas.col(i) - rho.head(d_);
      L_.triangularView<Eigen::Lower>().solveInPlace(z_);
      v_ = z_;
      L_.transpose().triangularView<Eigen::Upper>().solveInPlace(v_);
      gradient.head(d_) += coefficients(i) * v_;
      dL_.noalias() += coefficients(i) * v_ * z_.transpose();
      total += coefficients(i);
    }
    dL_.diagonal().array() -= total / L_.diagonal().array();
    add_factor_gradient(dL_, L_, gradient.data());
  }

  // No closed-form Fisher information in this parametrisation: the host uses the plain
  // gradient (and says so in events.jsonl) when natural_gradient = true.
  void mean(const Eigen::Ref<const Eigen::VectorXd>& rho, Eigen::Ref<Eigen::VectorXd> theta) const override {
    theta = rho.head(d_);
  }
  void distribution(const Eigen::Ref<const Eigen::VectorXd>& rho,
                    Eigen::Ref<Eigen::VectorXd> out) const override {
    out = rho;
  }
  void distribution_backward(const Eigen::Ref<const Eigen::VectorXd>&,
                             const Eigen::Ref<const Eigen::VectorXd>& upstream,
                             Eigen::Ref<Eigen::VectorXd> gradient) const override {
    gradient += upstream;
  }

 private:
  Eigen::Index d_;
  double initial_std_;
  // Scratch: the interface's methods are const, and the host never calls one instance
  // from two threads at once.
  mutable Eigen::MatrixXd L_, dL_;
  mutable Eigen::VectorXd z_ = Eigen::VectorXd(d_), v_;
};

// D_alpha(P || Q) for P = N(mu_p, S_p), Q = N(mu_q, S_q), with S_a = alpha S_q + (1 - alpha) S_p:
//   alpha/2 delta^T S_a^-1 delta - 1/(2(alpha - 1)) log(det S_a / (det S_p^(1-alpha) det S_q^alpha)),
// delta = mu_p - mu_q; +inf where S_a is not positive definite (the divergence is infinite).
class FullRenyi final : public pois::Divergence {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("alpha", 2.0, "order alpha (> 0, != 1; the POIS bounds need 2)")
        .greater_than(0);
  }
  FullRenyi(const pois::Params& p, const pois::Context&) : alpha_(p.real("alpha")) {
    // A refusal the schema's range cannot express: the host points at the manifest's key.
    if (alpha_ == 1.0)
      throw pois::ParamError("alpha", "must not be 1 (the KL divergence has another formula)");
  }

  std::string_view family() const override { return family_name; }
  double order() const override { return alpha_; }

  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Ref<Eigen::VectorXd> values) const override {
    for (Eigen::Index t = 0; t < p.cols(); ++t) values(t) = column(p, q, t, nullptr);
  }

  // dD/dmu_p = alpha w and dD/dS_p = G = alpha(alpha-1)/2 w w^T + (S_a^-1 - S_p^-1)/2 with
  // w = S_a^-1 delta; through S_p = L L^T, dD/dL = 2 G L.
  void evaluate_with_gradient(const Eigen::Ref<const Eigen::MatrixXd>& p,
                              const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::VectorXd> values,
                              Eigen::Ref<Eigen::MatrixXd> grad_p) const override {
    for (Eigen::Index t = 0; t < p.cols(); ++t) values(t) = column(p, q, t, &grad_p);
  }

 private:
  double column(const Eigen::Ref<const Eigen::MatrixXd>& p, const Eigen::Ref<const Eigen::MatrixXd>& q,
                Eigen::Index t, Eigen::Ref<Eigen::MatrixXd>* grad_p) const {
    if (p.rows() != q.rows() || p.cols() != q.cols())
      throw std::invalid_argument("full-renyi: p and q must have the same shape");
    const Eigen::Index d = dimension_of(p.rows(), "full-renyi");
    const double a = alpha_;
    Eigen::MatrixXd Lp, Lq;
    unpack_factor(p.col(t).data(), d, Lp);
    unpack_factor(q.col(t).data(), d, Lq);
    const Eigen::MatrixXd Sp = Lp * Lp.transpose(), Sq = Lq * Lq.transpose();
    const Eigen::MatrixXd Sa = a * Sq + (1.0 - a) * Sp;
    const Eigen::LLT<Eigen::MatrixXd> llt(Sa);
    if (grad_p) grad_p->col(t).setZero();
    if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().array() > 0.0).all())
      return std::numeric_limits<double>::infinity();
    const Eigen::VectorXd delta = p.col(t).head(d) - q.col(t).head(d);
    const Eigen::VectorXd w = llt.solve(delta);
    // Log-determinants as sums of logs: 2 sum log L_kk (the stored log diagonals for P and Q).
    const double logdet_a = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double logdet_p = 2.0 * Lp.diagonal().array().log().sum();
    const double logdet_q = 2.0 * Lq.diagonal().array().log().sum();
    const double value =
        0.5 * a * delta.dot(w) - (logdet_a - (1.0 - a) * logdet_p - a * logdet_q) / (2.0 * (a - 1.0));
    if (!std::isfinite(value)) return std::numeric_limits<double>::infinity();
    if (grad_p) {
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d, d);
      const Eigen::MatrixXd Sp_inv =
          Lp.triangularView<Eigen::Lower>().transpose().solve(Lp.triangularView<Eigen::Lower>().solve(I));
      const Eigen::MatrixXd G = 0.5 * a * (a - 1.0) * w * w.transpose() + 0.5 * (llt.solve(I) - Sp_inv);
      const Eigen::MatrixXd dL = 2.0 * G * Lp;
      auto g = grad_p->col(t);
      g.head(d) = a * w;
      add_factor_gradient(dL, Lp, g.data());
    }
    return value;
  }

  double alpha_;
};

}  // namespace

POIS_PARAMETER_DISTRIBUTION(full_gaussian, FullGaussian,
                            "Gaussian N(mu, L L^T) with a full covariance (family full-gaussian)")
POIS_DIVERGENCE(full_renyi, FullRenyi,
                "Exact Renyi divergence between full-covariance Gaussians (family full-gaussian)")
