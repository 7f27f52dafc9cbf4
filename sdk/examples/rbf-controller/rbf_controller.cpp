// A radial-basis-function controller a = W phi(s) + b: a deterministic controller for the
// [policy] slot of p-pois, n-pois and pgpe, whose hyperpolicy samples one theta = [W; b]
// per episode.
//
// phi_c(s) = exp(-|u(s) - c|^2 / (2 width^2)) for C fixed centres c in [-1, 1]^O, where u
// maps each observation coordinate to [-1, 1] over the declared observation box (unbounded
// coordinates are divided by `scale`). The centres are drawn once, at construction, from a
// generator seeded by `centres_seed`: every instance made from the same parameters has
// the same centres, as the host requires (it makes one instance per sampling thread).
//
// theta = [W (A x C, column-major); b (A)].
#include <cmath>
#include <stdexcept>
#include <vector>

#include <pois/pois.hpp>

namespace {

class RbfController final : public pois::Controller {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .integer("centres", 16, "number C of radial basis functions")
        .range(1, 4096)
        .real("width", 0.3, "width of each basis function in the normalised [-1, 1] coordinates")
        .greater_than(0)
        .real("scale", 1.0, "unbounded observation coordinates are divided by this")
        .greater_than(0)
        .integer("centres_seed", 1, "seed of the centres' positions")
        .at_least(0);
  }

  RbfController(const pois::Params& p, const pois::Context& c)
      : obs_(static_cast<Eigen::Index>(c.observation_space.dim())),
        act_(static_cast<Eigen::Index>(c.action_space.dim())),
        centres_count_(static_cast<Eigen::Index>(p.integer("centres"))),
        inv_two_width2_(1.0 / (2.0 * p.real("width") * p.real("width"))),
        offset_(obs_),
        inv_half_range_(obs_),
        centres_(obs_, centres_count_),
        u_(obs_),
        phi_(centres_count_) {
    if (obs_ == 0 || act_ == 0) throw std::invalid_argument("rbf-controller needs observations and actions");
    const pois::Box& box = c.observation_space;
    for (Eigen::Index j = 0; j < obs_; ++j) {
      const bool bounded =
          std::isfinite(box.low(j)) && std::isfinite(box.high(j)) && box.high(j) > box.low(j);
      offset_(j) = bounded ? 0.5 * (box.low(j) + box.high(j)) : 0.0;
      inv_half_range_(j) = bounded ? 2.0 / (box.high(j) - box.low(j)) : 1.0 / p.real("scale");
    }
    pois::Rng rng(static_cast<std::uint64_t>(p.integer("centres_seed")));
    for (Eigen::Index k = 0; k < centres_count_; ++k)
      for (Eigen::Index j = 0; j < obs_; ++j) centres_(j, k) = rng.uniform(-1.0, 1.0);
  }

  std::size_t parameter_count() const override {
    return static_cast<std::size_t>(act_ * centres_count_ + act_);
  }
  Eigen::VectorXd initial_parameters(pois::Rng&) const override {
    return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameter_count()));
  }

  // actions.col(k) from params.col(k) and observations.col(k) only. Called once per lane
  // step with the K lanes' states: no allocation here (u_ and phi_ were sized in the
  // constructor).
  void act(const Eigen::Ref<const Eigen::MatrixXd>& params, const Eigen::Ref<const Eigen::MatrixXd>& obs,
           Eigen::Ref<Eigen::MatrixXd> actions) override {
    for (Eigen::Index k = 0; k < obs.cols(); ++k) {
      for (Eigen::Index j = 0; j < obs_; ++j) u_(j) = (obs(j, k) - offset_(j)) * inv_half_range_(j);
      for (Eigen::Index c = 0; c < centres_count_; ++c)
        phi_(c) = std::exp(-(u_ - centres_.col(c)).squaredNorm() * inv_two_width2_);
      const double* w = params.col(k).data();
      for (Eigen::Index i = 0; i < act_; ++i) {
        double a = w[act_ * centres_count_ + i];
        for (Eigen::Index c = 0; c < centres_count_; ++c) a += w[i + act_ * c] * phi_(c);
        actions(i, k) = a;
      }
    }
  }

  // N-POIS learns each group with its own hyperpolicy block: here, each action's weights
  // and bias ("output"), or everything at once ("all").
  std::vector<std::string> groupings() const override { return {"output", "all"}; }
  std::vector<std::size_t> parameter_groups(std::string_view grouping) const override {
    const auto n = parameter_count();
    if (grouping == "all") return std::vector<std::size_t>(n, 0);
    if (grouping != "output") return {};
    std::vector<std::size_t> group(n);
    for (std::size_t j = 0; j < n; ++j) group[j] = j % static_cast<std::size_t>(act_);
    return group;
  }

 private:
  Eigen::Index obs_, act_, centres_count_;
  double inv_two_width2_;
  Eigen::VectorXd offset_, inv_half_range_;
  Eigen::MatrixXd centres_;  // O x C, in normalised coordinates
  Eigen::VectorXd u_, phi_;  // scratch of one state
};

}  // namespace

POIS_CONTROLLER(rbf_controller, RbfController, "a = W phi(s) + b with Gaussian radial basis functions phi")
