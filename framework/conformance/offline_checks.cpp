// Step rules and optimizers on the quadratic test surrogate: the result never lowers the
// surrogate, what they report is what happened, and they keep to their limits.
#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "conformance/checks.hpp"
#include "conformance/quadratic_surrogate.hpp"
#include "core/count.hpp"
#include "pois/optimization.hpp"
#include "pois/rng.hpp"

namespace pois::conformance {

namespace {

constexpr Eigen::Index dim = 4;

// Where a rule starts: a well-scaled bowl far from its top, a steep narrow one near its top
// (any step sized for the flat directions overshoots), and a point next to the maximiser.
struct Scenario {
  const char* name;
  Eigen::VectorXd curvatures;
  double distance;
};

std::vector<Scenario> scenarios() {
  Eigen::VectorXd flat(dim), steep(dim);
  flat << 1.0, 2.0, 3.0, 4.0;
  steep << 1e3, 1e2, 10.0, 1.0;
  return {{"well scaled", flat, 3.0}, {"steep", steep, 0.05}, {"next to the maximiser", flat, 1e-6}};
}

struct Problem {
  QuadraticSurrogate f;
  Eigen::VectorXd x0;
};

Problem make_problem(const Scenario& s, std::uint64_t seed, std::uint64_t index) {
  Rng rng = Rng::derive(seed, 5, index, Rng::initialization);
  QuadraticSurrogate f(s.curvatures, rng);
  Eigen::VectorXd u(dim);
  for (Eigen::Index i = 0; i < dim; ++i) u(i) = rng.normal();
  Eigen::VectorXd x0 = f.maximiser() + s.distance * u.normalized();
  f.set_behavioural(x0);
  return {std::move(f), std::move(x0)};
}

// A declared integer limit on evaluations or iterations, the names the shipped step rules
// and optimizers use.
const ParamSpec* declared_limit(const ParamSchema& schema) {
  for (const char* name : {"max_evaluations", "max_iterations"})
    if (const ParamSpec* s = schema.find(name); s && s->type == ParamType::integer) return s;
  return nullptr;
}

// The small value a limit check sets: 3, or the nearest the declaration admits.
std::int64_t small_limit(const ParamSpec& s) {
  std::int64_t v = 3;
  if (s.min && v < *s.min) v = static_cast<std::int64_t>(std::ceil(*s.min + (s.min_exclusive ? 1 : 0)));
  if (s.max && v > *s.max) v = static_cast<std::int64_t>(std::floor(*s.max - (s.max_exclusive ? 1 : 0)));
  return v;
}

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(a));
}

struct StepRecord {
  std::string where;
  Eigen::VectorXd x0;
  double before = 0.0;
  StepResult result;
  long counted = 0;
};

// Runs `steps` steps of `rule` from the problem's x0, as the offline loop does.
std::vector<StepRecord> run_steps(StepRule& rule, Problem& p, const std::string& name, int steps) {
  std::vector<StepRecord> out;
  rule.begin_phase(static_cast<std::size_t>(dim));
  Eigen::VectorXd x = p.x0, n(dim);
  SurrogatePoint at;
  for (int k = 0; k < steps; ++k) {
    p.f.evaluate(x, at, Derivatives::value_and_gradient);
    p.f.direction(x, at.gradient, n);
    const double slope = at.gradient.dot(n);
    if (!(slope > 0.0)) break;
    const long before = p.f.evaluations();
    StepRecord r{name + ", step " + std::to_string(k + 1), x, p.f.value(x), {}, 0};
    r.result = rule.step(p.f, StepRequest{x, at, n, slope});
    r.counted = p.f.evaluations() - before;
    out.push_back(r);
    if (r.result.x.size() != dim || !r.result.x.array().isFinite().all()) break;
    x = r.result.x;
  }
  return out;
}

}  // namespace

CheckResults check_step_rule(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::step_rule);
  const char* never_lower = "never lowers the surrogate";
  const char* reports = "reports its point, value and evaluations";
  const char* limits = "keeps to its evaluation limit";
  const char* state_check = "restore(state()) makes later steps identical";

  guarded_check(out, never_lower, [&] {
    std::uint64_t index = 0;
    std::size_t total = 0;
    for (const auto& s : scenarios()) {
      auto rule = maker.make_as<StepRule>(context);
      Problem p = make_problem(s, options.seed, index++);
      for (const auto& rec : run_steps(*rule, p, s.name, 5)) {
        ++total;
        const bool sized = rec.result.x.size() == dim && rec.result.x.array().isFinite().all();
        const double after = sized ? p.f.value(rec.result.x) : NAN;
        if (!(after >= rec.before))
          return out.push_back(failed(never_lower, rec.where + ": L went from " + format_real(rec.before) +
                                                       " to " + format_real(after) + " (step size " +
                                                       format_real(rec.result.step_size) + ")"));
      }
    }
    out.push_back(passed(never_lower, count(total, "step") + " on three concave quadratics"));
  });
  guarded_check(out, reports, [&] {
    std::uint64_t index = 0;
    std::size_t total = 0;
    for (const auto& s : scenarios()) {
      auto rule = maker.make_as<StepRule>(context);
      Problem p = make_problem(s, options.seed, index++);
      for (const auto& rec : run_steps(*rule, p, s.name, 5)) {
        ++total;
        if (rec.result.x.size() != dim)
          return out.push_back(failed(reports, rec.where + ": x has " + std::to_string(rec.result.x.size()) +
                                                   " entries, expected " + std::to_string(dim)));
        const double actual = p.f.value(rec.result.x);
        if (!close(rec.result.value, actual))
          return out.push_back(failed(reports, rec.where + ": reports L = " + format_real(rec.result.value) +
                                                   ", L(x) is " + format_real(actual)));
        if (rec.result.evaluations != rec.counted)
          return out.push_back(failed(reports, rec.where + ": reports " +
                                                   std::to_string(rec.result.evaluations) +
                                                   " evaluations, made " + std::to_string(rec.counted)));
      }
    }
    out.push_back(passed(reports, count(total, "step") + ": value is L(x), evaluations as counted"));
  });

  guarded_check(out, limits, [&] {
    const ParamSpec* spec = declared_limit(maker.info.schema);
    long limit = 1000;
    ComponentMaker limited = maker;
    std::string what = "no declared limit: at most 1000 evaluations per step";
    if (spec) {
      limit = small_limit(*spec);
      limited.params.set(spec->name, ParamValue(static_cast<std::int64_t>(limit)));
      what = "'" + spec->name + "' = " + std::to_string(limit) + ": at most that many evaluations per step";
    }
    std::uint64_t index = 0;
    for (const auto& s : scenarios()) {
      auto rule = limited.make_as<StepRule>(context);
      Problem p = make_problem(s, options.seed, index++);
      for (const auto& rec : run_steps(*rule, p, s.name, 5))
        if (rec.counted > limit)
          return out.push_back(
              failed(limits, rec.where + ": " + count(rec.counted, "evaluation") + " with " + what));
    }
    out.push_back(passed(limits, what));
  });

  guarded_check(out, state_check, [&] {
    auto a = maker.make_as<StepRule>(context), b = maker.make_as<StepRule>(context);
    Problem p = make_problem(scenarios()[0], options.seed, 0);
    const auto first = run_steps(*a, p, "", 2);
    if (first.empty()) return out.push_back(failed(state_check, "no step was taken"));
    const Eigen::VectorXd state = a->state();
    b->begin_phase(static_cast<std::size_t>(dim));
    b->restore(state);
    const Eigen::VectorXd x = first.back().result.x;
    SurrogatePoint at;
    Eigen::VectorXd n(dim);
    p.f.evaluate(x, at, Derivatives::value_and_gradient);
    p.f.direction(x, at.gradient, n);
    const double slope = at.gradient.dot(n);
    const StepResult ra = a->step(p.f, StepRequest{x, at, n, slope});
    const StepResult rb = b->step(p.f, StepRequest{x, at, n, slope});
    if (ra.x != rb.x || ra.value != rb.value)
      return out.push_back(failed(state_check, "the restored rule's next step went elsewhere (L " +
                                                   format_real(rb.value) + " against " +
                                                   format_real(ra.value) + ")"));
    out.push_back(passed(state_check, state.size() ? std::to_string(state.size()) + " state values"
                                                   : "stateless (empty state)"));
  });
  return out;
}

CheckResults check_optimizer(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::optimizer);
  const char* never_lower = "never lowers the surrogate";
  const char* reports = "reports its point, value and evaluations";
  const char* limits = "keeps to its iteration limits";
  const PhaseLimits phase_limits{50, 1e-6, 1e-8};

  struct Run {
    std::string where;
    Eigen::VectorXd x0;
    double before;
    PhaseResult result;
    long counted;
    double after;
  };
  std::vector<Run> runs;
  guarded_check(out, never_lower, [&] {
    std::uint64_t index = 0;
    for (const auto& s : scenarios()) {
      auto opt = maker.make_as<Optimizer>(context);
      Problem p = make_problem(s, options.seed, index++);
      const long before = p.f.evaluations();
      PhaseResult r = opt->optimize(p.f, p.x0, phase_limits);
      const long counted = p.f.evaluations() - before;
      const bool sized = r.x.size() == dim && r.x.array().isFinite().all();
      runs.push_back({s.name, p.x0, p.f.value(p.x0), r, counted, sized ? p.f.value(r.x) : NAN});
      if (!(runs.back().after >= runs.back().before))
        return out.push_back(failed(never_lower, std::string(s.name) + ": L went from " +
                                                     format_real(runs.back().before) + " to " +
                                                     format_real(runs.back().after) + " (" + r.status + ")"));
    }
    out.push_back(passed(never_lower, count(runs.size(), "phase") + " on concave quadratics"));
  });

  guarded_check(out, reports, [&] {
    for (const auto& r : runs) {
      if (r.result.x.size() != dim)
        return out.push_back(
            failed(reports, r.where + ": x has " + count(r.result.x.size(), "entry", "entries")));
      if (!close(r.result.value, r.after))
        return out.push_back(failed(reports, r.where + ": reports L = " + format_real(r.result.value) +
                                                 ", L(x) is " + format_real(r.after)));
      if (r.result.evaluations != r.counted)
        return out.push_back(failed(reports, r.where + ": reports " + std::to_string(r.result.evaluations) +
                                                 " evaluations, made " + std::to_string(r.counted)));
    }
    if (runs.empty()) return out.push_back(failed(reports, "no phase ran"));
    out.push_back(passed(reports, "value is L(x), evaluations as counted"));
  });

  guarded_check(out, limits, [&] {
    for (const auto& r : runs)
      if (r.result.iterations > phase_limits.max_iterations)
        return out.push_back(failed(limits, r.where + ": " + std::to_string(r.result.iterations) +
                                                " iterations with max_iterations " +
                                                std::to_string(phase_limits.max_iterations)));
    // Tight limits: the host's, and a declared one set small too.
    ComponentMaker limited = maker;
    std::string what = "max_iterations 3";
    if (const ParamSpec* spec = declared_limit(maker.info.schema)) {
      const std::int64_t v = small_limit(*spec);
      limited.params.set(spec->name, ParamValue(v));
      what += " and '" + spec->name + "' = " + std::to_string(v);
    }
    const PhaseLimits tight{3, phase_limits.gradient_tolerance, phase_limits.improvement_tolerance};
    std::uint64_t index = 0;
    for (const auto& s : scenarios()) {
      auto opt = limited.make_as<Optimizer>(context);
      Problem p = make_problem(s, options.seed, index++);
      const PhaseResult r = opt->optimize(p.f, p.x0, tight);
      if (r.iterations > tight.max_iterations)
        return out.push_back(
            failed(limits, std::string(s.name) + ": " + count(r.iterations, "iteration") + " with " + what));
    }
    out.push_back(passed(limits, "iterations within max_iterations 50, and within " + what));
  });
  return out;
}

}  // namespace pois::conformance
