// Value functions: finite predictions, fits reproducible from the generator, state()
// restoring a fit exactly, and each prediction from its own column only.
#include <Eigen/Core>
#include <cmath>

#include "conformance/checks.hpp"
#include "conformance/finite_difference.hpp"
#include "pois/rng.hpp"
#include "pois/value_function.hpp"

namespace pois::conformance {

CheckResults check_value_function(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::value_function);
  const auto no = static_cast<Eigen::Index>(context.observation_space.dim());
  constexpr Eigen::Index columns = 40, horizon = 20;
  Rng rng = Rng::derive(options.seed, 0, 0, Rng::initialization);
  Eigen::MatrixXd states(no, columns);
  Eigen::VectorXd steps(columns), targets(columns);
  for (Eigen::Index t = 0; t < columns; ++t) {
    for (Eigen::Index i = 0; i < no; ++i) states(i, t) = rng.uniform(-1.8, 1.8);
    steps(t) = static_cast<double>(t % horizon);
    targets(t) =
        std::sin(states(0, t)) + 0.5 * states.col(t).squaredNorm() + 0.1 * steps(t) + 0.05 * rng.normal();
  }
  auto fit_seed = [&] { return Rng::derive(options.seed, 3, 0, Rng::initialization); };

  const char* finite = "predictions finite before and after a fit";
  guarded_check(out, finite, [&] {
    auto v = maker.make_as<ValueFunction>(context);
    Eigen::VectorXd before(columns), after(columns);
    v->predict(states, steps, before);
    Rng r = fit_seed();
    v->fit(states, steps, targets, r);
    v->predict(states, steps, after);
    if (!all_finite(before))
      return out.push_back(failed(finite, "a prediction before the first fit is not finite"));
    if (!all_finite(after)) return out.push_back(failed(finite, "a prediction after a fit is not finite"));
    out.push_back(passed(finite, std::to_string(columns) + " states"));
  });

  const char* seeded = "fits reproducible from the generator";
  guarded_check(out, seeded, [&] {
    auto a = maker.make_as<ValueFunction>(context), b = maker.make_as<ValueFunction>(context);
    Eigen::VectorXd pa(columns), pb(columns);
    for (int round = 0; round < 2; ++round) {
      Rng ra = fit_seed(), rb = fit_seed();
      a->fit(states, steps, targets, ra);
      b->fit(states, steps, targets, rb);
    }
    a->predict(states, steps, pa);
    b->predict(states, steps, pb);
    for (Eigen::Index t = 0; t < columns; ++t)
      if (pa(t) != pb(t))
        return out.push_back(failed(seeded, "two instances fitted alike predict " + format_real(pa(t)) +
                                                " and " + format_real(pb(t)) + " at state " +
                                                std::to_string(t)));
    out.push_back(passed(seeded, "two instances, two fits each, predict bit for bit alike"));
  });

  const char* restore = "restore(state()) leaves predictions and later fits unchanged";
  guarded_check(out, restore, [&] {
    auto a = maker.make_as<ValueFunction>(context), b = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    a->fit(states, steps, targets, r);
    b->restore(a->state());
    Eigen::VectorXd pa(columns), pb(columns);
    a->predict(states, steps, pa);
    b->predict(states, steps, pb);
    for (Eigen::Index t = 0; t < columns; ++t)
      if (pa(t) != pb(t))
        return out.push_back(failed(restore, "restored instance predicts " + format_real(pb(t)) +
                                                 ", the original " + format_real(pa(t)) + " at state " +
                                                 std::to_string(t)));
    Rng ra = fit_seed(), rb = fit_seed();
    const Eigen::VectorXd shifted = targets.array() + 1.0;
    a->fit(states, steps, shifted, ra);
    b->fit(states, steps, shifted, rb);
    a->predict(states, steps, pa);
    b->predict(states, steps, pb);
    for (Eigen::Index t = 0; t < columns; ++t)
      if (pa(t) != pb(t))
        return out.push_back(failed(restore, "after one more fit, restored instance predicts " +
                                                 format_real(pb(t)) + ", the original " +
                                                 format_real(pa(t))));
    out.push_back(passed(restore, "bit for bit, before and after another fit"));
  });

  const char* columns_check = "each prediction from its own state only";
  guarded_check(out, columns_check, [&] {
    auto v = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    v->fit(states, steps, targets, r);
    Eigen::VectorXd batch(columns), single(1), perturbed(columns);
    v->predict(states, steps, batch);
    for (Eigen::Index t = 0; t < columns; t += 7) {
      v->predict(states.col(t), steps.segment(t, 1), single);
      if (auto d = columns_differ(batch.segment(t, 1), single))
        return out.push_back(
            failed(columns_check, "state " + std::to_string(t) + " alone, then in a batch: " + *d));
    }
    Eigen::MatrixXd other = states;
    other.col(0).array() += 0.5;
    v->predict(other, steps, perturbed);
    if (auto d = columns_differ(batch.tail(columns - 1), perturbed.tail(columns - 1), 1))
      return out.push_back(failed(columns_check, "changing state 0 changed another prediction: " + *d));
    out.push_back(passed(columns_check, "predict() per state equals the batch's"));
  });

  const char* allocation_check = "predict() allocates nothing after warm-up";
  guarded_check(out, allocation_check, [&] {
    const AllocationCounter& counter = options.allocations;
    if (!counter.start || !counter.stop)
      return out.push_back({allocation_check, Outcome::skip, "no allocation counter in this host"});
    if (counter.interposed && !counter.interposed())
      return out.push_back(
          failed(allocation_check, "malloc is not interposed: allocations cannot be counted"));
    auto v = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    v->fit(states, steps, targets, r);
    Eigen::VectorXd values(columns);
    v->predict(states, steps, values);
    counter.start();
    for (int i = 0; i < 10; ++i) v->predict(states, steps, values);
    const long allocations = counter.stop();
    if (allocations > 0)
      return out.push_back(
          failed(allocation_check, std::to_string(allocations) + " allocations in 10 calls"));
    out.push_back(
        passed(allocation_check, "0 allocations in 10 calls of " + std::to_string(columns) + " states"));
  });
  return out;
}

}  // namespace pois::conformance
