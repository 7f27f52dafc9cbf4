// The cross-entropy method (Rubinstein 1999; Szita and Lorincz 2006 for policies) over a
// controller's parameters: an algorithm for [algorithm] name = "cross-entropy".
//
// It is parameter-based: the sampler draws each episode's controller parameters theta_i
// from the [hyperpolicy] N(mu, diag(sigma^2)) at rho = [mu; log sigma] (the
// diagonal-gaussian family's layout), and the batch holds them as the columns of
// Batch::parameters. Each update keeps the elite, the ceil(elite_fraction N) episodes with
// the highest returns, and refits the Gaussian to their parameters:
//   mu    <- smoothing mu    + (1 - smoothing) mean(elite theta)
//   sigma <- max(min_std, smoothing sigma + (1 - smoothing) std(elite theta)).
// No gradient, no importance weights, no step rule. The floor on sigma keeps the search
// from collapsing onto the first good elite.
//
// Everything is computed on the calling thread in episode order, so the update is the
// same for any number of threads; every rank of a distributed run receives the whole
// batch (distribute() keeps its default, false) and computes the same update. rho is all
// the method keeps, so state() and restore() keep their defaults (no state).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <pois/algorithm.hpp>
#include <pois/algorithms/validate_components.hpp>
#include <pois/plugin.hpp>
#include <pois/settings.hpp>

namespace {

struct CrossEntropySettings {
  double elite_fraction = 0.2;
  double smoothing = 0.2;
  double min_std = 0.01;
};

class CrossEntropy final : public pois::Algorithm {
 public:
  using S = CrossEntropySettings;
  // Declared once: the manifest's validation, the defaults, `pois plugins --verbose` and
  // the run directory's manifest copy all come from it.
  static const pois::SettingsSchema<S>& settings_schema() {
    static const pois::SettingsSchema<S> schema = [] {
      pois::SettingsSchema<S> s;
      s.real("elite_fraction", &S::elite_fraction,
             "share of the batch's best episodes the Gaussian is refit to")
          .range(0, 1, true, false)
          .real("smoothing", &S::smoothing, "weight of the previous mean and deviation in each refit")
          .range(0, 1, false, true)
          .real("min_std", &S::min_std, "floor on each standard deviation after a refit")
          .greater_than(0);
      return s;
    }();
    return schema;
  }

  static pois::AlgorithmSpec spec() {
    pois::AlgorithmSpec a;
    a.behaviour = pois::Behaviour::parameter_based;
    a.settings = settings_schema().params();
    a.slots = {
        // The sampler's controller; the update never calls it (optional = true).
        {"policy", {pois::Kind::controller}, "", "", "deterministic controller a = u_theta(s)", "", true},
        {"hyperpolicy",
         {pois::Kind::parameter_distribution},
         "gaussian",
         "diagonal-gaussian",
         "N(mu, diag(sigma^2)) over the controller's parameters, rho = [mu; log sigma]",
         "diagonal-gaussian"},
    };
    a.columns = {{"elite_return_mean", "mean return of the elite episodes"},
                 {"elite_return_min", "the lowest return that made the elite"},
                 {"elite_count", "episodes in the elite", true}};
    return a;
  }

  CrossEntropy(const pois::Params& settings, const pois::AlgorithmComponents& components)
      : settings_(settings_schema().read(settings)), hyperpolicy_(components.hyperpolicy) {
    pois::validate_components("cross-entropy", spec(), components);
    dimension_ = static_cast<Eigen::Index>(hyperpolicy_->dimension());
    set_parameters(components.initial_parameters);
  }

  pois::Behaviour behaviour() const override { return pois::Behaviour::parameter_based; }
  const Eigen::VectorXd& parameters() const override { return rho_; }
  void set_parameters(const Eigen::VectorXd& x) override {
    if (x.size() != 2 * dimension_)
      throw std::invalid_argument("cross-entropy: rho has " + std::to_string(x.size()) +
                                  " entries, expected " + std::to_string(2 * dimension_) +
                                  " (mean and log std of " + std::to_string(dimension_) + " parameters)");
    rho_ = x;
  }

  pois::IterationReport update(const pois::Batch& batch) override {
    pois::IterationReport report;
    const auto n = static_cast<Eigen::Index>(batch.episodes());
    // A non-finite return would sort anywhere: the host reports the episode that had it.
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(batch.returns(i)))
        throw pois::EpisodeError(static_cast<std::size_t>(i), "the return is not finite");
    if (n == 0) {
      report.events.push_back("empty batch; parameters unchanged");
      return report;
    }
    // Best returns first; ties in episode order, so the elite is a function of the batch.
    std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](Eigen::Index a, Eigen::Index b) { return batch.returns(a) > batch.returns(b); });
    const auto elite = std::max<Eigen::Index>(
        1, std::min<Eigen::Index>(n, static_cast<Eigen::Index>(std::ceil(settings_.elite_fraction * n))));

    Eigen::VectorXd mean = Eigen::VectorXd::Zero(dimension_), second = Eigen::VectorXd::Zero(dimension_);
    double elite_return = 0;
    for (Eigen::Index e = 0; e < elite; ++e) {
      mean += batch.parameters.col(order[static_cast<std::size_t>(e)]);
      elite_return += batch.returns(order[static_cast<std::size_t>(e)]);
    }
    mean /= static_cast<double>(elite);
    for (Eigen::Index e = 0; e < elite; ++e)
      second += (batch.parameters.col(order[static_cast<std::size_t>(e)]) - mean).array().square().matrix();
    const Eigen::VectorXd std_elite = (second / static_cast<double>(elite)).cwiseSqrt();

    const double keep = settings_.smoothing;
    auto mu = rho_.head(dimension_);
    auto log_std = rho_.tail(dimension_);
    mu = keep * mu + (1 - keep) * mean;
    for (Eigen::Index j = 0; j < dimension_; ++j)
      log_std(j) =
          std::log(std::max(settings_.min_std, keep * std::exp(log_std(j)) + (1 - keep) * std_elite(j)));

    report.columns = {elite_return / static_cast<double>(elite),
                      batch.returns(order[static_cast<std::size_t>(elite - 1)]), static_cast<double>(elite)};
    return report;
  }

 private:
  CrossEntropySettings settings_;
  const pois::ParameterDistribution* hyperpolicy_;
  Eigen::Index dimension_ = 0;
  Eigen::VectorXd rho_;
};

}  // namespace

POIS_ALGORITHM(cross_entropy, CrossEntropy,
               "Cross-entropy method: refit a diagonal Gaussian over controller parameters to the elite")
