#include "algorithms/policy_gradient/pgpe.hpp"

#include <stdexcept>
#include <string>

#include "algorithms/shared/gradient_step.hpp"
#include "algorithms/shared/packed_state.hpp"

namespace pois {

ParamSchema pgpe_schema() {
  return ParamSchema()
      .choice("baseline", "optimal", {"optimal", "mean", "none"},
              "per-component variance-minimising baseline, the batch mean return, or none")
      .boolean("symmetric", false, "symmetric sampling: antithetic pairs theta = mu +- eps (needs even N)");
}

PgpeSettings read_pgpe_settings(const Params& p) {
  PgpeSettings s;
  if (p.contains("baseline")) {
    const std::string& b = p.string("baseline");
    s.baseline = b == "mean" ? BaselineKind::mean : b == "none" ? BaselineKind::none : BaselineKind::optimal;
  }
  if (p.contains("symmetric")) s.symmetric = p.boolean("symmetric");
  return s;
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

Pgpe::Pgpe(const PgpeSettings& settings, const AlgorithmComponents& components)
    : settings_(settings), components_(components) {
  validate_components(*find_algorithm("pgpe"), components);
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
