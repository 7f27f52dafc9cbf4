#include "nlopt_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <nlopt.hpp>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace pois::nlopt_plugin {
namespace {

struct MethodName {
  Method method;
  const char* name;
  nlopt::algorithm algorithm;
};

constexpr MethodName method_names[] = {
    {Method::lbfgs, "lbfgs", nlopt::LD_LBFGS},
    {Method::mma, "mma", nlopt::LD_MMA},
    {Method::ccsaq, "ccsaq", nlopt::LD_CCSAQ},
    {Method::slsqp, "slsqp", nlopt::LD_SLSQP},
    {Method::cobyla, "cobyla", nlopt::LN_COBYLA},
    {Method::bobyqa, "bobyqa", nlopt::LN_BOBYQA},
    {Method::nelder_mead, "nelder-mead", nlopt::LN_NELDERMEAD},
};

std::vector<std::string> all_method_names() {
  std::vector<std::string> v;
  for (const auto& m : method_names) v.emplace_back(m.name);
  return v;
}

std::string quoted_constrained_names() {
  std::string s;
  for (const auto& m : method_names) {
    if (!takes_constraints(m.method)) continue;
    s += (s.empty() ? "\"" : ", \"") + std::string(m.name) + "\"";
  }
  return s;
}

const MethodName& lookup(Method m) {
  for (const auto& e : method_names)
    if (e.method == m) return e;
  throw std::logic_error("unknown method");
}

Method parse_method(const std::string& name) {
  for (const auto& e : method_names)
    if (name == e.name) return e.method;
  throw std::invalid_argument("parameter 'algorithm': unknown algorithm \"" + name + "\"");
}

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    default:
      return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

bool all_finite(const Eigen::VectorXd& v) {
  return v.allFinite();
}

// Everything the NLopt callbacks share during one phase: the surrogate, a one-point cache
// (NLopt asks for objective and constraint at the same x), the best point seen and the
// first failure, which stops NLopt instead of escaping through its C code.
class Phase {
 public:
  Phase(Surrogate& f, Mode mode, double d_max, std::size_t n) : f_(f), mode_(mode), d_max_(d_max) {
    x_.resize(static_cast<Eigen::Index>(n));
    cached_x_.resize(static_cast<Eigen::Index>(n));
  }

  void attach(nlopt::opt* opt) { opt_ = opt; }
  // NLopt sees the region shrunk by `margin`, so its boundary iterates, which violate
  // the constraint by roundoff (SLSQP ends at d2 - d_max ~ 1e-13), stay truly feasible.
  void set_margin(double margin) { margin_ = margin; }
  void set_finite_rejections(bool finite) { finite_rejections_ = finite; }
  // NLopt's maxeval is not strict (L-BFGS may evaluate past it in a line search): the
  // objective stops NLopt itself once `calls` objective calls are spent.
  void set_max_objective_calls(int calls) { max_objective_calls_ = calls; }
  bool budget_spent() const { return budget_spent_; }

  // Evaluates x at `level` (or reuses the cached point); returns false when the
  // surrogate reports a non-finite quantity. Throws what the surrogate throws.
  bool evaluate(const double* x, Derivatives level) {
    const std::size_t bytes = static_cast<std::size_t>(x_.size()) * sizeof(double);
    if (cache_valid_ && level <= cached_level_ && std::memcmp(x, cached_x_.data(), bytes) == 0)
      return cached_ok_;
    cache_valid_ = false;
    std::memcpy(x_.data(), x, bytes);
    ++evaluations_;
    bool ok = f_.evaluate(x_, point_, level);
    ok = ok && std::isfinite(point_.value) && std::isfinite(point_.estimate) &&
         std::isfinite(point_.divergence);
    if (ok && level != Derivatives::value_only) {
      check_size(point_.gradient, "gradient");
      ok = all_finite(point_.gradient);
      if (ok && level == Derivatives::value_gradient_and_parts) {
        check_size(point_.estimate_gradient, "estimate_gradient");
        check_size(point_.divergence_gradient, "divergence_gradient");
        ok = all_finite(point_.estimate_gradient) && all_finite(point_.divergence_gradient);
      }
    }
    std::memcpy(cached_x_.data(), x, bytes);
    cached_level_ = level;
    cached_ok_ = ok;
    cache_valid_ = true;
    if (ok) consider(x_, point_);
    return ok;
  }

  // Starts the record with x0 (the fallback whatever happens next).
  void set_start(const Eigen::VectorXd& x0, const SurrogatePoint& p) {
    best_x_ = x0;
    best_value_ = p.value;
    best_estimate_ = p.estimate;
    best_divergence_ = p.divergence;
    worst_objective_ = mode_ == Mode::trust_region ? p.estimate : p.value;
    worst_constraint_ = p.divergence - d_max_;
  }

  double objective(unsigned n, const double* x, double* grad) {
    if (stopping_) return fallback_objective(n, grad);
    if (objective_calls_ >= max_objective_calls_) {
      budget_spent_ = true;
      halt();
      return fallback_objective(n, grad);
    }
    try {
      const Derivatives level = grad ? (mode_ == Mode::trust_region ? Derivatives::value_gradient_and_parts
                                                                    : Derivatives::value_and_gradient)
                                     : Derivatives::value_only;
      ++objective_calls_;
      const bool trust = mode_ == Mode::trust_region;
      if (!evaluate(x, level))
        return reject_non_finite(n, grad,
                                 finite_rejections_ ? worst_objective_ - (1.0 + std::abs(worst_objective_))
                                                    : -std::numeric_limits<double>::infinity());
      consecutive_rejections_ = 0;
      worst_objective_ = std::min(worst_objective_, trust ? point_.estimate : point_.value);
      if (grad) {
        const Eigen::VectorXd& g = trust ? point_.estimate_gradient : point_.gradient;
        std::memcpy(grad, g.data(), n * sizeof(double));
      }
      return trust ? point_.estimate : point_.value;
    } catch (...) {
      return stop_exception(n, grad);
    }
  }

  double constraint(unsigned n, const double* x, double* grad) {
    if (stopping_) {
      if (grad) std::fill(grad, grad + n, 0.0);
      return 0.0;
    }
    try {
      if (!evaluate(x, grad ? Derivatives::value_gradient_and_parts : Derivatives::value_only))
        return reject_non_finite(n, grad,
                                 finite_rejections_ ? worst_constraint_ + 1.0 + std::abs(worst_constraint_)
                                                    : std::numeric_limits<double>::infinity());
      worst_constraint_ = std::max(worst_constraint_, point_.divergence - d_max_);
      if (grad) std::memcpy(grad, point_.divergence_gradient.data(), n * sizeof(double));
      return point_.divergence - (d_max_ - margin_);
    } catch (...) {
      stop_exception(n, grad);
      return 0.0;
    }
  }

  const Eigen::VectorXd& best_x() const { return best_x_; }
  double best_value() const { return best_value_; }
  double best_estimate() const { return best_estimate_; }
  double best_divergence() const { return best_divergence_; }
  int evaluations() const { return evaluations_; }
  int objective_calls() const { return objective_calls_; }
  const std::exception_ptr& error() const { return error_; }
  bool non_finite() const { return non_finite_; }
  int rejections() const { return rejections_; }
  static constexpr int max_consecutive_rejections = 20;
  const SurrogatePoint& point() const { return point_; }

 private:
  void check_size(const Eigen::VectorXd& v, const char* what) const {
    if (v.size() != x_.size())
      throw std::logic_error(std::string("surrogate returned a ") + what + " of size " +
                             std::to_string(v.size()) + " for dimension " + std::to_string(x_.size()));
  }

  // Bound mode: the highest finite value. Trust region: the highest estimate among points
  // with d2 <= d_max exactly (NLopt's constraint tolerance does not widen the region).
  void consider(const Eigen::VectorXd& x, const SurrogatePoint& p) {
    if (mode_ == Mode::bound) {
      if (p.value > best_value_) record(x, p);
    } else if (p.divergence <= d_max_ && p.estimate > best_estimate_) {
      record(x, p);
    }
  }
  void record(const Eigen::VectorXd& x, const SurrogatePoint& p) {
    best_x_ = x;
    best_value_ = p.value;
    best_estimate_ = p.estimate;
    best_divergence_ = p.divergence;
  }

  double fallback_objective(unsigned n, double* grad) const {
    if (grad) std::fill(grad, grad + n, 0.0);
    return mode_ == Mode::trust_region ? best_estimate_ : best_value_;
  }
  // A non-finite point (d2 overflow: a target much wider than the behaviour) is infinitely
  // bad, not an error: gradient-based methods get -inf (objective) or +inf (constraint) and
  // back off; derivative-free ones get a finite value worse than any seen, because COBYLA
  // 2.7.1 loops forever on infinities. The point never enters the record. Many in a row
  // mean NLopt cannot recover: stop.
  double reject_non_finite(unsigned n, double* grad, double value) {
    ++rejections_;
    if (grad) std::fill(grad, grad + n, 0.0);
    if (++consecutive_rejections_ >= max_consecutive_rejections) {
      non_finite_ = true;
      halt();
      return fallback_objective(n, grad);
    }
    return value;
  }
  double stop_exception(unsigned n, double* grad) {
    if (!error_) error_ = std::current_exception();
    halt();
    return fallback_objective(n, grad);
  }
  void halt() {
    stopping_ = true;
    if (opt_) opt_->force_stop();
  }

  Surrogate& f_;
  Mode mode_;
  double d_max_;
  double margin_ = 0.0;
  bool finite_rejections_ = false;
  double worst_objective_ = 0.0, worst_constraint_ = 0.0;  // over accepted points
  nlopt::opt* opt_ = nullptr;

  Eigen::VectorXd x_, cached_x_;
  SurrogatePoint point_;
  bool cache_valid_ = false, cached_ok_ = false;
  Derivatives cached_level_ = Derivatives::value_only;

  Eigen::VectorXd best_x_;
  double best_value_ = -std::numeric_limits<double>::infinity();
  double best_estimate_ = -std::numeric_limits<double>::infinity();
  double best_divergence_ = 1.0;

  int evaluations_ = 0, objective_calls_ = 0, rejections_ = 0, consecutive_rejections_ = 0;
  bool stopping_ = false, non_finite_ = false, budget_spent_ = false;
  int max_objective_calls_ = std::numeric_limits<int>::max();
  std::exception_ptr error_;
};

double objective_thunk(unsigned n, const double* x, double* grad, void* data) {
  return static_cast<Phase*>(data)->objective(n, x, grad);
}
double constraint_thunk(unsigned n, const double* x, double* grad, void* data) {
  return static_cast<Phase*>(data)->constraint(n, x, grad);
}

std::string exception_text(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& ex) {
    return ex.what();
  } catch (...) {
    return "unknown exception";
  }
}

// A callback may signal roundoff the NLopt way, by throwing nlopt::roundoff_limited.
bool is_roundoff(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const nlopt::roundoff_limited&) {
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace

bool uses_gradient(Method m) {
  return m == Method::lbfgs || m == Method::mma || m == Method::ccsaq || m == Method::slsqp;
}

bool takes_constraints(Method m) {
  return m == Method::mma || m == Method::ccsaq || m == Method::slsqp || m == Method::cobyla;
}

ParamSchema NloptOptimizer::schema() {
  ParamSchema s;
  s.choice("algorithm", "lbfgs", all_method_names(),
           "NLopt algorithm: LD_LBFGS, LD_MMA, LD_CCSAQ, LD_SLSQP, LN_COBYLA, LN_BOBYQA, LN_NELDERMEAD");
  s.choice("mode", "bound", {"bound", "trust-region"},
           "maximise the bound, or the estimate subject to d2 <= d_max");
  s.real("d_max", 1.1, "trust-region radius on the Renyi divergence d2 (mode trust-region)")
      .greater_than(1.0);
  // NLopt counts evaluations in an int.
  s.integer("max_evaluations", 200, "NLopt maxeval: objective evaluations per offline phase").range(1, 1e9);
  s.real("xtol_rel", 1e-6, "NLopt relative tolerance on x (0: off)").at_least(0.0);
  s.real("ftol_rel", 1e-8, "NLopt relative tolerance on the objective (0: off)").at_least(0.0);
  s.real("ftol_abs", 1e-6, "NLopt absolute tolerance on the objective (0: off)").at_least(0.0);
  s.real("constraint_tolerance", 0.0, "NLopt tolerance on the trust-region constraint").at_least(0.0);
  s.real("initial_step", 0.1, "derivative-free methods: initial step per coordinate (0: NLopt's choice)")
      .at_least(0.0);
  s.real("max_time", 0.0, "NLopt maxtime in seconds per phase (0: off)").at_least(0.0);
  s.boolean("warm_start", true,
            "trust-region: start NLopt from the natural-gradient step to d2 ~ 1 + (d_max - 1)/2, not x0");
  return s;
}

NloptOptimizer::NloptOptimizer(const Params& params, const Context& /*context*/)
    : method_(parse_method(params.string("algorithm"))),
      mode_(params.string("mode") == "trust-region" ? Mode::trust_region : Mode::bound),
      d_max_(params.real("d_max")),
      max_evaluations_(params.integer("max_evaluations")),
      xtol_rel_(params.real("xtol_rel")),
      ftol_rel_(params.real("ftol_rel")),
      ftol_abs_(params.real("ftol_abs")),
      constraint_tolerance_(params.real("constraint_tolerance")),
      initial_step_(params.real("initial_step")),
      max_time_(params.real("max_time")),
      warm_start_(params.boolean("warm_start")) {
  // Ranges and choices are the schema's; only what spans parameters is checked here.
  if (mode_ == Mode::trust_region && !takes_constraints(method_))
    throw std::invalid_argument(
        "parameter 'algorithm': \"" + params.string("algorithm") +
        "\" takes no nonlinear constraints; with mode = \"trust-region\" use one of " +
        quoted_constrained_names());
  if (!(xtol_rel_ > 0.0) && !(ftol_rel_ > 0.0) && !(ftol_abs_ > 0.0))
    throw std::invalid_argument(
        "parameters 'xtol_rel', 'ftol_rel', 'ftol_abs': at least one tolerance must be positive "
        "(NLopt disables unset criteria)");
}

PhaseResult NloptOptimizer::optimize(Surrogate& f, const Eigen::VectorXd& x0, const PhaseLimits& limits) {
  const std::size_t n = static_cast<std::size_t>(x0.size());
  const bool gradient = uses_gradient(method_);
  const bool trust = mode_ == Mode::trust_region;
  PhaseResult result;
  result.x = x0;

  Phase phase(f, mode_, d_max_, n);
  // x0 first: it is the fallback, and its gradient decides whether to start at all.
  const bool warm = trust && warm_start_;
  const Derivatives start_level =
      (gradient || warm) ? (trust ? Derivatives::value_gradient_and_parts : Derivatives::value_and_gradient)
                         : Derivatives::value_only;
  bool start_ok = false;
  try {
    start_ok = phase.evaluate(x0.data(), start_level);
  } catch (...) {
    result.value = std::numeric_limits<double>::quiet_NaN();
    result.evaluations = phase.evaluations();
    result.status = "surrogate threw at x0";
    result.warnings.push_back("nlopt: surrogate threw at x0: " + exception_text(std::current_exception()));
    return result;
  }
  if (!start_ok) {
    result.value = phase.point().value;
    result.evaluations = phase.evaluations();
    result.status = "non-finite surrogate at x0";
    result.warnings.push_back("nlopt: non-finite surrogate at x0; staying at x0");
    return result;
  }
  phase.set_start(x0, phase.point());
  phase.set_finite_rejections(!gradient);
  result.value = phase.best_value();

  if (gradient && !trust && n > 0) {
    try {
      Eigen::VectorXd direction(static_cast<Eigen::Index>(n));
      const Eigen::VectorXd g = phase.point().gradient;
      f.direction(x0, g, direction);
      const double slope = g.dot(direction);
      if (std::isfinite(slope) && std::sqrt(std::max(slope, 0.0)) < limits.gradient_tolerance) {
        result.evaluations = phase.evaluations();
        result.status = "gradient below tolerance at x0";
        return result;
      }
    } catch (...) {
      result.evaluations = phase.evaluations();
      result.status = "surrogate threw at x0";
      result.warnings.push_back("nlopt: surrogate direction threw at x0: " +
                                exception_text(std::current_exception()));
      return result;
    }
  }

  // Trust region: at x0 the divergence is stationary (d2 = 1, gradient 0), so a method that
  // linearises the constraint there (SLSQP) steps far outside and crawls back. Start NLopt
  // instead from the natural-gradient step of the estimate sized by the second-order link
  // d2 ~ 1 + dx^T F dx to half the radius, halved until feasible.
  Eigen::VectorXd start = x0;
  if (warm && n > 0) {
    try {
      const Eigen::VectorXd g = phase.point().estimate_gradient;
      Eigen::VectorXd direction(static_cast<Eigen::Index>(n));
      f.direction(x0, g, direction);
      const double slope = g.dot(direction);
      if (std::isfinite(slope) && slope > 0.0) {
        double t = std::sqrt(0.5 * (d_max_ - 1.0) / slope);
        Eigen::VectorXd trial(static_cast<Eigen::Index>(n));
        for (int k = 0; k < 20; ++k, t *= 0.5) {
          trial = x0 + t * direction;
          if (phase.evaluate(trial.data(), Derivatives::value_only) &&
              phase.point().divergence <= d_max_ - 1e-9 * d_max_) {
            start = trial;
            break;
          }
        }
      }
    } catch (...) {
      result.warnings.push_back("nlopt: surrogate threw while warm-starting; starting at x0: " +
                                exception_text(std::current_exception()));
    }
  }

  std::string failure;  // why NLopt stopped early, if it did
  try {
    nlopt::opt opt(lookup(method_).algorithm, static_cast<unsigned>(n));
    phase.attach(&opt);
    opt.set_max_objective(&objective_thunk, &phase);
    if (trust) {
      phase.set_margin(constraint_tolerance_ + 1e-9 * d_max_);
      opt.add_inequality_constraint(&constraint_thunk, &phase, constraint_tolerance_);
    }
    opt.set_maxeval(static_cast<int>(max_evaluations_));
    phase.set_max_objective_calls(static_cast<int>(max_evaluations_));
    opt.set_xtol_rel(xtol_rel_);
    opt.set_ftol_rel(ftol_rel_);
    opt.set_ftol_abs(ftol_abs_);
    if (max_time_ > 0.0) opt.set_maxtime(max_time_);
    if (!gradient && initial_step_ > 0.0) opt.set_initial_step(initial_step_);
    std::vector<double> x(start.data(), start.data() + n);
    double fx = 0.0;
    result.status = result_text(opt.optimize(x, fx));
  } catch (const nlopt::roundoff_limited&) {
    failure = "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    if (phase.budget_spent() && !phase.error() && !phase.non_finite())
      result.status = result_text(nlopt::MAXEVAL_REACHED);
    else if (phase.error() && is_roundoff(phase.error()))
      failure = "roundoff limited";
    else if (phase.error())
      failure = "stopped: surrogate threw: " + exception_text(phase.error());
    else if (phase.non_finite())
      failure = "stopped: non-finite surrogate";
    else
      failure = "forced stop";
  } catch (const std::bad_alloc&) {
    failure = "out of memory";
  } catch (const std::invalid_argument& e) {
    failure = std::string("invalid arguments: ") + e.what();
  } catch (const std::exception& e) {
    failure = phase.error() ? "stopped: surrogate threw: " + exception_text(phase.error())
                            : std::string("failure: ") + e.what();
  }
  if (!failure.empty()) {
    result.status = failure;
    result.warnings.push_back("nlopt " + std::string(lookup(method_).name) + ": " + failure +
                              "; keeping the best " + (trust ? "feasible " : "") + "point seen");
  }

  if (phase.rejections() > 0)
    result.warnings.push_back("nlopt " + std::string(lookup(method_).name) + ": " +
                              std::to_string(phase.rejections()) +
                              " non-finite surrogate evaluations rejected (divergence overflow or NaN)");
  if (trust && failure.empty() && phase.best_x() == x0)
    result.warnings.push_back("nlopt " + std::string(lookup(method_).name) +
                              ": no feasible point improved the estimate; staying at x0");
  result.x = phase.best_x();
  result.value = phase.best_value();
  result.iterations = phase.objective_calls();
  result.evaluations = phase.evaluations();
  return result;
}

}  // namespace pois::nlopt_plugin
