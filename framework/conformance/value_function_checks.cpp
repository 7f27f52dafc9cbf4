// Value functions: finite predictions, fits reproducible from the generator, state()
// restoring a fit exactly, each prediction from its own column only, fit rounds additive
// over any split of the batch into blocks (what distributed runs rely on), and a
// non-finite round sum reported, not a crash.
#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "conformance/checks.hpp"
#include "conformance/finite_difference.hpp"
#include "core/count.hpp"
#include "pois/rng.hpp"
#include "pois/value_function.hpp"
#include "pois/value_function_fit.hpp"

namespace pois::conformance {

namespace {}  // namespace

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
    pois::fit_in_one_block(*v, states, steps, targets, r);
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
      pois::fit_in_one_block(*a, states, steps, targets, ra);
      pois::fit_in_one_block(*b, states, steps, targets, rb);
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
    pois::fit_in_one_block(*a, states, steps, targets, r);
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
    pois::fit_in_one_block(*a, states, steps, shifted, ra);
    pois::fit_in_one_block(*b, states, steps, shifted, rb);
    a->predict(states, steps, pa);
    b->predict(states, steps, pb);
    for (Eigen::Index t = 0; t < columns; ++t)
      if (pa(t) != pb(t))
        return out.push_back(failed(restore, "after one more fit, restored instance predicts " +
                                                 format_real(pb(t)) + ", the original " +
                                                 format_real(pa(t))));
    out.push_back(passed(restore, "bit for bit, before and after another fit"));
  });

  const char* additive = "fit rounds additive over blocks and repeatable";
  guarded_check(out, additive, [&] {
    // Every round of two fits: the sum over the batch in one block, then over uneven
    // blocks (one of them a single column), then in one block again.
    const std::vector<Eigen::Index> one = {0}, split = {0, 1, 9, 10, 23, 31};
    auto v = maker.make_as<ValueFunction>(context);
    FitRound round;
    int rounds = 0;
    double worst = 0.0;
    for (int fit = 0; fit < 2; ++fit) {
      Rng r = fit_seed();
      v->begin_fit(columns, r);
      while (v->next_round(round)) {
        if (++rounds > 100000) return out.push_back(failed(additive, "more than 100000 rounds in two fits"));
        if (round.sum_size < 0) return out.push_back(failed(additive, "a round with a negative sum size"));
        const Eigen::VectorXd whole = round_sum_in_blocks(*v, round, states, steps, targets, one);
        const Eigen::VectorXd parts = round_sum_in_blocks(*v, round, states, steps, targets, split);
        const Eigen::VectorXd again = round_sum_in_blocks(*v, round, states, steps, targets, one);
        for (Eigen::Index i = 0; i < whole.size(); ++i) {
          if (std::bit_cast<std::uint64_t>(whole(i)) != std::bit_cast<std::uint64_t>(again(i)))
            return out.push_back(failed(additive, "round " + std::to_string(rounds) + ", entry " +
                                                      std::to_string(i) + ": the same columns sum to " +
                                                      format_real(whole(i)) + ", then " +
                                                      format_real(again(i))));
          const double scale = 1.0 + std::abs(whole(i));
          const double error = std::abs(whole(i) - parts(i)) / scale;
          if (!(error <= 1e-9))
            return out.push_back(failed(additive, "round " + std::to_string(rounds) + ", entry " +
                                                      std::to_string(i) + ": one block sums to " +
                                                      format_real(whole(i)) + ", six blocks to " +
                                                      format_real(parts(i))));
          worst = std::max(worst, error);
        }
        v->finish_round(parts);
      }
    }
    if (rounds == 0) return out.push_back(failed(additive, "a fit of no rounds"));
    out.push_back(passed(
        additive, count(rounds, "round") + " of two fits, one block vs six: relative " + format_real(worst)));
  });

  const char* non_finite = "a non-finite round sum is an error, not a crash";
  guarded_check(out, non_finite, [&] {
    auto v = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    v->begin_fit(columns, r);
    FitRound round;
    if (!v->next_round(round)) return out.push_back(failed(non_finite, "a fit of no rounds"));
    std::string outcome = "finish_round() accepted it";
    try {
      v->finish_round(Eigen::VectorXd::Constant(round.sum_size, std::numeric_limits<double>::quiet_NaN()));
    } catch (const std::exception& e) {
      outcome = std::string("finish_round() threw: ") + e.what();
    }
    // A later fit starts afresh and predicts finite values.
    auto fresh = maker.make_as<ValueFunction>(context);
    v->restore(fresh->state());
    Rng again = fit_seed();
    fit_in_one_block(*v, states, steps, targets, again);
    Eigen::VectorXd values(columns);
    v->predict(states, steps, values);
    if (!all_finite(values))
      return out.push_back(failed(non_finite, "after a NaN sum (" + outcome +
                                                  ") and a restore, a new fit predicts non-finite values"));
    out.push_back(passed(non_finite, outcome));
  });

  const char* columns_check = "each prediction from its own state only";
  guarded_check(out, columns_check, [&] {
    auto v = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    pois::fit_in_one_block(*v, states, steps, targets, r);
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
    if (auto why = allocations_uncountable(counter, allocation_check)) return out.push_back(*why);
    auto v = maker.make_as<ValueFunction>(context);
    Rng r = fit_seed();
    pois::fit_in_one_block(*v, states, steps, targets, r);
    Eigen::VectorXd values(columns);
    v->predict(states, steps, values);
    counter.start();
    for (int i = 0; i < 10; ++i) v->predict(states, steps, values);
    const long allocations = counter.stop();
    if (allocations > 0)
      return out.push_back(failed(allocation_check, count(allocations, "allocation") + " in 10 calls"));
    out.push_back(
        passed(allocation_check, "0 allocations in 10 calls of " + std::to_string(columns) + " states"));
  });
  return out;
}

}  // namespace pois::conformance
