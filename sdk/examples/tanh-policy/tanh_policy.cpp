// A Gaussian action policy whose mean saturates: a ~ N(limit tanh(W s + b), diag(sigma^2)),
// with a learned, state-independent log sigma. An action policy for a-pois, reinforce,
// trpo and ppo.
//
// The policy belongs to the diagonal-gaussian family: forward writes, per state, the
// family's distribution parameters [mean (A); log std (A)], and the host samples actions
// and computes log-densities and divergences from those. The policy itself therefore
// only writes the map theta -> [mean; log std] and its vector-Jacobian product.
//
// theta = [W (A x O, column-major); b (A, if bias); log sigma (A)].
#include <cmath>
#include <stdexcept>

#include <pois/pois.hpp>

namespace {

class TanhPolicy final : public pois::ActionPolicy {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("limit", 3.0, "the mean lies in (-limit, limit)")
        .greater_than(0)
        .boolean("bias", false, "add a learned bias b inside the tanh")
        .real("initial_std", 1.0, "initial sigma of every action dimension")
        .greater_than(0);
  }

  TanhPolicy(const pois::Params& p, const pois::Context& c)
      : obs_(static_cast<Eigen::Index>(c.observation_space.dim())),
        act_(static_cast<Eigen::Index>(c.action_space.dim())),
        limit_(p.real("limit")),
        bias_(p.boolean("bias")),
        initial_std_(p.real("initial_std")) {
    if (obs_ == 0 || act_ == 0) throw std::invalid_argument("tanh-policy needs observations and actions");
  }

  std::string_view family() const override { return pois::diagonal_gaussian; }
  std::size_t parameter_count() const override {
    return static_cast<std::size_t>(act_ * obs_ + (bias_ ? act_ : 0) + act_);
  }
  // W = 0 and b = 0: the mean starts at 0 everywhere.
  Eigen::VectorXd initial_parameters(pois::Rng&) const override {
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
    theta.tail(act_).setConstant(std::log(initial_std_));
    return theta;
  }

  void forward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& obs,
               Eigen::Ref<Eigen::MatrixXd> dist) override {
    check(theta, obs);
    // One column at a time with the same operations in the same order: a state's
    // distribution must not depend on how many states are evaluated together (Eigen's
    // matrix products round differently for different column counts).
    for (Eigen::Index t = 0; t < obs.cols(); ++t)
      for (Eigen::Index i = 0; i < act_; ++i) {
        dist(i, t) = limit_ * std::tanh(preactivation(theta, obs, i, t));
        dist(act_ + i, t) = theta(theta.size() - act_ + i);
      }
  }

  // gradient += sum_t J_t^T upstream_t, with J_t = d [mean_t; log std_t] / d theta.
  // Recomputes the tanh: an instance may be handed any states, so nothing is cached.
  void backward(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::MatrixXd>& obs,
                const Eigen::Ref<const Eigen::MatrixXd>& upstream,
                Eigen::Ref<Eigen::VectorXd> gradient) override {
    check(theta, obs);
    const Eigen::Index nw = act_ * obs_, log_std = theta.size() - act_;
    for (Eigen::Index t = 0; t < obs.cols(); ++t)
      for (Eigen::Index i = 0; i < act_; ++i) {
        const double h = std::tanh(preactivation(theta, obs, i, t));
        const double dz = upstream(i, t) * limit_ * (1.0 - h * h);  // d mean / d z = limit (1 - tanh^2)
        for (Eigen::Index j = 0; j < obs_; ++j) gradient(i + act_ * j) += dz * obs(j, t);
        if (bias_) gradient(nw + i) += dz;
        gradient(log_std + i) += upstream(act_ + i, t);
      }
  }

 private:
  double preactivation(const Eigen::Ref<const Eigen::VectorXd>& theta,
                       const Eigen::Ref<const Eigen::MatrixXd>& obs, Eigen::Index i, Eigen::Index t) const {
    double z = bias_ ? theta(act_ * obs_ + i) : 0.0;
    for (Eigen::Index j = 0; j < obs_; ++j) z += theta(i + act_ * j) * obs(j, t);
    return z;
  }
  // A wrong shape is an exception with a message (the host names this component), never
  // a read out of bounds.
  void check(const Eigen::Ref<const Eigen::VectorXd>& theta,
             const Eigen::Ref<const Eigen::MatrixXd>& obs) const {
    if (theta.size() != static_cast<Eigen::Index>(parameter_count()) || obs.rows() != obs_)
      throw std::invalid_argument("tanh-policy: theta or the observations have the wrong size");
  }

  Eigen::Index obs_, act_;
  double limit_;
  bool bias_;
  double initial_std_;
};

}  // namespace

POIS_ACTION_POLICY(tanh_policy, TanhPolicy, "a ~ N(limit tanh(W s + b), diag(sigma^2)), sigma learned")
