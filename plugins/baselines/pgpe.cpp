#include "pgpe.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "pois/algorithms/gradient_step.hpp"
#include "pois/algorithms/packed_state.hpp"
#include "pois/algorithms/slots.hpp"
#include "pois/algorithms/validate_components.hpp"

namespace pois {

const SettingsSchema<PgpeSettings>& Pgpe::settings_schema() {
  using S = PgpeSettings;
  static const SettingsSchema<S> schema =
      SettingsSchema<S>()
          .choice("baseline", &S::baseline,
                  {{"optimal", BaselineKind::optimal},
                   {"mean", BaselineKind::mean},
                   {"none", BaselineKind::none}},
                  "per-component variance-minimising baseline, the batch mean return, or none")
          .boolean("symmetric", &S::symmetric,
                   "symmetric sampling: antithetic pairs theta = mu +- eps (needs even N)");
  return schema;
}

AlgorithmSpec Pgpe::spec() {
  AlgorithmSpec a;
  a.behaviour = Behaviour::parameter_based;
  a.settings = settings_schema().params();
  a.slots = {slots::controller(), slots::hyperpolicy(),
             slots::step({Kind::step_rule}, "adam", "step rule along the gradient, once per batch")};
  return a;
}

void leave_out_baselines(BaselineKind kind, const Eigen::MatrixXd& scores, const Eigen::VectorXd& values,
                         Eigen::Index group, Eigen::MatrixXd& out) {
  const Eigen::Index p = scores.rows(), n = scores.cols();
  out.setZero(p, n);
  if (kind != BaselineKind::optimal && kind != BaselineKind::mean) return;
  if (group >= n) return;  // nobody left to estimate from
  // Per group g: rows [0, p) sum_k s_jk^2 R_k, rows [p, 2p) sum_k s_jk^2 (optimal), or the
  // one row sum_k R_k (mean); before(g) and after(g) sum the groups on either side.
  const bool optimal = kind == BaselineKind::optimal;
  const Eigen::Index rows = optimal ? 2 * p : 1, groups = (n + group - 1) / group;
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(rows, groups);
  for (Eigen::Index i = 0; i < n; ++i) {
    auto col = sums.col(i / group);
    if (!optimal) {
      col(0) += values(i);
      continue;
    }
    for (Eigen::Index j = 0; j < p; ++j) {
      const double sq = scores(j, i) * scores(j, i);
      col(j) += sq * values(i);
      col(p + j) += sq;
    }
  }
  Eigen::MatrixXd after = Eigen::MatrixXd::Zero(rows, groups);
  for (Eigen::Index g = groups - 2; g >= 0; --g) after.col(g) = after.col(g + 1) + sums.col(g + 1);
  Eigen::VectorXd before = Eigen::VectorXd::Zero(rows), others(rows);
  for (Eigen::Index g = 0; g < groups; ++g) {
    others = before + after.col(g);
    const Eigen::Index lo = g * group, size = std::min(group, n - lo);
    if (!optimal) {
      out.middleCols(lo, size).setConstant(others(0) / static_cast<double>(n - size));
    } else {
      for (Eigen::Index j = 0; j < p; ++j)
        out.block(j, lo, 1, size).setConstant(others(p + j) > 0.0 ? others(j) / others(p + j) : 0.0);
    }
    before += sums.col(g);
  }
}

void pgpe_gradient(const ParameterDistribution& hyperpolicy, const PgpeSettings& settings,
                   const Eigen::VectorXd& rho, const Eigen::MatrixXd& thetas, const Eigen::VectorXd& returns,
                   Eigen::VectorXd& g) {
  const Eigen::Index p = rho.size(), n = returns.size();
  g.setZero(p);
  if (n == 0) return;
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(p, n);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  for (Eigen::Index i = 0; i < n; ++i)
    hyperpolicy.log_density_gradient(rho, thetas.col(i), one, scores.col(i));
  Eigen::MatrixXd baselines;
  leave_out_baselines(settings.baseline, scores, returns, settings.symmetric ? 2 : 1, baselines);
  for (Eigen::Index i = 0; i < n; ++i)
    g.array() += scores.col(i).array() * (returns(i) - baselines.col(i).array());
  g /= static_cast<double>(n);
}

Pgpe::Pgpe(const Params& settings, const AlgorithmComponents& components)
    : Pgpe(settings_schema().read(settings), components) {}

Pgpe::Pgpe(const PgpeSettings& settings, const AlgorithmComponents& components)
    : settings_(settings), components_(components) {
  validate_components("pgpe", spec(), components);
  const std::size_t episodes = components.episodes;
  if (settings.symmetric && episodes % 2 != 0)
    throw std::invalid_argument("pgpe: symmetric sampling needs an even number of episodes (run.episodes = " +
                                std::to_string(episodes) + ")");
  set_parameters(components.initial_parameters);
  components_.step_rule->begin_phase(static_cast<std::size_t>(rho_.size()));
}

void Pgpe::set_parameters(const Eigen::VectorXd& x) {
  if (x.size() != static_cast<Eigen::Index>(components_.hyperpolicy->parameter_count()))
    throw std::invalid_argument("pgpe: rho has " + std::to_string(x.size()) + " entries, the hyperpolicy " +
                                std::to_string(components_.hyperpolicy->parameter_count()));
  rho_ = x;
}

IterationReport Pgpe::update(const Batch& batch) {
  IterationReport report;
  if (batch.episodes() == 0) {
    report.events.push_back("empty batch; parameters unchanged");
    return report;
  }
  pgpe_gradient(*components_.hyperpolicy, settings_, rho_, batch.parameters, batch.returns, gradient_);
  rho_ = gradient_step(*components_.step_rule, rho_, gradient_, report);
  return report;
}

Eigen::VectorXd Pgpe::state() const {
  return StateWriter().block(components_.step_rule->state()).done();
}

void Pgpe::restore(const Eigen::VectorXd& state) {
  StateReader r(state, "pgpe");
  const Eigen::VectorXd step = r.block();
  r.finish();
  components_.step_rule->restore(step);
}

}  // namespace pois
