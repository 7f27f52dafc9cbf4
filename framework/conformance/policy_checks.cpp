// Action policies and controllers: gradients against central differences, column
// independence, finite outputs; controllers also allocate nothing per call.
#include <Eigen/Core>

#include "conformance/checks.hpp"
#include "conformance/finite_difference.hpp"
#include "core/count.hpp"
#include "pois/policy.hpp"
#include "pois/rng.hpp"

namespace pois::conformance {

namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double scale) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = scale * rng.normal();
  return m;
}

// States inside the test observation box [-2, 2].
Eigen::MatrixXd random_states(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(-1.8, 1.8);
  return m;
}

// A point away from the initial one, where every parameter matters.
Eigen::VectorXd away_from(const Eigen::VectorXd& theta0, Rng& rng) {
  Eigen::VectorXd theta = theta0;
  for (Eigen::Index j = 0; j < theta.size(); ++j) theta(j) += 0.3 * rng.normal();
  return theta;
}

}  // namespace

CheckResults check_action_policy(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::action_policy);
  const auto no = static_cast<Eigen::Index>(context.observation_space.dim());
  const auto na = static_cast<Eigen::Index>(context.action_space.dim());
  constexpr Eigen::Index columns = 6;
  Rng rng = Rng::derive(options.seed, 0, 0, Rng::initialization);

  auto policy = maker.make_as<ActionPolicy>(context);
  if (policy->family() != diagonal_gaussian) {
    out.push_back(failed("distribution layout known", "family \"" + std::string(policy->family()) +
                                                          "\": the checker knows the layout of \"" +
                                                          std::string(diagonal_gaussian) + "\" only"));
    return out;
  }
  const Eigen::Index rows = 2 * na;
  const auto np = static_cast<Eigen::Index>(policy->parameter_count());
  Eigen::VectorXd theta;
  const char* initial = "initial parameters sized and finite";
  guarded_check(out, initial, [&] {
    Eigen::VectorXd theta0 = policy->initial_parameters(rng);
    if (theta0.size() != np)
      return out.push_back(
          failed(initial, count(theta0.size(), "value") + " for parameter_count() " + std::to_string(np)));
    if (!all_finite(theta0)) return out.push_back(failed(initial, "not finite"));
    theta = away_from(theta0, rng);
    out.push_back(passed(initial, count(np, "parameter")));
  });
  if (theta.size() != np) return out;
  const Eigen::MatrixXd states = random_states(no, columns, rng);
  const Eigen::MatrixXd upstream = random_matrix(rows, columns, rng, 1.0);

  const char* gradient = "backward() against central differences";
  guarded_check(out, gradient, [&] {
    Eigen::MatrixXd dist(rows, columns);
    policy->forward(theta, states, dist);
    if (!all_finite(dist)) return out.push_back(failed(gradient, "forward() output not finite"));
    // backward adds to what `gradient` holds.
    Eigen::VectorXd g = Eigen::VectorXd::Ones(np);
    policy->backward(theta, states, upstream, g);
    g.array() -= 1.0;
    // The same after a forward() at another point (no stale cache).
    Eigen::VectorXd elsewhere = theta;
    elsewhere.array() += 0.5;
    policy->forward(elsewhere, states, dist);
    Eigen::VectorXd g2 = Eigen::VectorXd::Zero(np);
    policy->backward(theta, states, upstream, g2);
    if (auto d = columns_differ(g, g2))
      return out.push_back(failed(gradient, "backward() after a forward() at another point differs: " + *d));
    auto f = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd m(rows, columns);
      policy->forward(x, states, m);
      return (m.array() * upstream.array()).sum();
    };
    if (auto d = gradient_mismatch(f, theta, g, "parameter")) return out.push_back(failed(gradient, *d));
    out.push_back(passed(gradient, "sum of upstream * forward() over " + std::to_string(columns) +
                                       " states, " + std::to_string(std::min<Eigen::Index>(np, 64)) +
                                       " parameters"));
  });

  const char* columns_check = "each column from its own state only";
  guarded_check(out, columns_check, [&] {
    Eigen::MatrixXd batch(rows, columns), single(rows, 1), perturbed(rows, columns);
    policy->forward(theta, states, batch);
    for (Eigen::Index t = 0; t < columns; ++t) {
      policy->forward(theta, states.col(t), single);
      if (auto d = columns_differ(batch.col(t), single))
        return out.push_back(failed(columns_check, "state " + std::to_string(t) +
                                                       " alone, then in a batch of " +
                                                       std::to_string(columns) + ": " + *d));
    }
    Eigen::MatrixXd other = states;
    other.col(0).array() += 0.7;
    policy->forward(theta, other, perturbed);
    if (auto d = columns_differ(batch.rightCols(columns - 1), perturbed.rightCols(columns - 1), 1))
      return out.push_back(failed(columns_check, "changing state 0 changed another column: " + *d));
    Eigen::VectorXd ga = Eigen::VectorXd::Zero(np), gb = Eigen::VectorXd::Zero(np);
    Eigen::MatrixXd up0 = upstream;
    up0.col(0).setZero();
    policy->backward(theta, states, up0, ga);
    policy->backward(theta, states.rightCols(columns - 1), upstream.rightCols(columns - 1), gb);
    if (auto d = columns_differ(ga, gb))
      return out.push_back(failed(columns_check,
                                  "backward() with column 0's upstream zero differs from "
                                  "backward() without column 0: " +
                                      *d));
    out.push_back(passed(columns_check, "forward() and backward() per state equal the batch's"));
  });
  return out;
}

CheckResults check_controller(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::controller);
  const auto no = static_cast<Eigen::Index>(context.observation_space.dim());
  const auto na = static_cast<Eigen::Index>(context.action_space.dim());
  constexpr Eigen::Index columns = 5;
  Rng rng = Rng::derive(options.seed, 0, 0, Rng::initialization);
  auto controller = maker.make_as<Controller>(context);
  const auto np = static_cast<Eigen::Index>(controller->parameter_count());

  Eigen::MatrixXd params(np, columns);
  const char* initial = "initial parameters sized and finite";
  bool ok = false;
  guarded_check(out, initial, [&] {
    Eigen::VectorXd theta0 = controller->initial_parameters(rng);
    if (theta0.size() != np)
      return out.push_back(
          failed(initial, count(theta0.size(), "value") + " for parameter_count() " + std::to_string(np)));
    if (!all_finite(theta0)) return out.push_back(failed(initial, "not finite"));
    for (Eigen::Index k = 0; k < columns; ++k) params.col(k) = away_from(theta0, rng);
    ok = true;
    out.push_back(passed(initial, count(np, "parameter")));
  });
  if (!ok) return out;
  const Eigen::MatrixXd states = random_states(no, columns, rng);
  Eigen::MatrixXd batch(na, columns);

  const char* finite = "actions finite";
  guarded_check(out, finite, [&] {
    controller->act(params, states, batch);
    Eigen::MatrixXd far(na, columns);
    controller->act(params * 10.0, states, far);
    if (!all_finite(batch) || !all_finite(far))
      return out.push_back(failed(finite, "an action is not finite"));
    out.push_back(passed(finite, std::to_string(columns) + " random parameter columns, also scaled by 10"));
  });

  const char* columns_check = "each column from its own parameters and state only";
  guarded_check(out, columns_check, [&] {
    controller->act(params, states, batch);
    Eigen::MatrixXd single(na, 1), perturbed(na, columns);
    for (Eigen::Index k = 0; k < columns; ++k) {
      controller->act(params.col(k), states.col(k), single);
      if (auto d = columns_differ(batch.col(k), single))
        return out.push_back(failed(columns_check, "column " + std::to_string(k) +
                                                       " alone, then in a batch of " +
                                                       std::to_string(columns) + ": " + *d));
    }
    Eigen::MatrixXd other_params = params, other_states = states;
    other_params.col(0).array() += 0.5;
    other_states.col(0).array() += 0.5;
    controller->act(other_params, other_states, perturbed);
    if (auto d = columns_differ(batch.rightCols(columns - 1), perturbed.rightCols(columns - 1), 1))
      return out.push_back(failed(columns_check, "changing column 0 changed another: " + *d));
    out.push_back(passed(columns_check, "act() per column equals the batch's"));
  });

  const char* allocation_check = "act() allocates nothing after warm-up";
  guarded_check(out, allocation_check, [&] {
    const AllocationCounter& counter = options.allocations;
    if (auto why = allocations_uncountable(counter, allocation_check)) return out.push_back(*why);
    controller->act(params, states, batch);
    counter.start();
    for (int i = 0; i < 10; ++i) controller->act(params, states, batch);
    const long allocations = counter.stop();
    if (allocations > 0)
      return out.push_back(failed(allocation_check, count(allocations, "allocation") + " in 10 calls"));
    out.push_back(passed(allocation_check, "0 allocations in 10 calls"));
  });

  const char* groups_check = "parameter groups valid";
  guarded_check(out, groups_check, [&] {
    for (const auto& grouping : controller->groupings()) {
      const auto groups = controller->parameter_groups(grouping);
      if (groups.size() != static_cast<std::size_t>(np))
        return out.push_back(failed(groups_check, "grouping \"" + grouping +
                                                      "\": " + std::to_string(groups.size()) +
                                                      " entries for " + count(np, "parameter")));
      std::size_t count = 0;
      for (auto g : groups) count = std::max(count, g + 1);
      std::vector<char> used(count, 0);
      for (auto g : groups) used[g] = 1;
      for (std::size_t g = 0; g < count; ++g)
        if (!used[g])
          return out.push_back(failed(
              groups_check, "grouping \"" + grouping + "\": group " + std::to_string(g) + " is empty"));
    }
    out.push_back(passed(groups_check, count(controller->groupings().size(), "grouping")));
  });
  return out;
}

}  // namespace pois::conformance
