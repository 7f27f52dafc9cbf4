// Environments: determinism, lane independence, no allocation after warm-up, finite
// outputs, observations inside the declared space. Episodes are short (options.steps).
#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include "conformance/checks.hpp"
#include "core/count.hpp"
#include "pois/environment.hpp"
#include "pois/rng.hpp"

namespace pois::conformance {

namespace {

struct Trajectory {
  std::string label;                 // "episode 3", "corner [1, -1]"
  std::vector<double> observations;  // the reset observation, then one per step
  std::vector<double> rewards;
  std::vector<std::uint8_t> terminals;
};

// What one lane runs: an episode index (its generators derive from it), when the lane
// starts it (a lane resets while others are mid-episode), and its actions: drawn
// uniformly from the box, or one constant action (a corner).
struct LanePlan {
  std::uint64_t episode = 0;
  std::size_t start_step = 0;
  std::optional<Eigen::VectorXd> constant_action;
};

// Finite bounds of an action box: an unbounded side is taken as +-1.
Eigen::VectorXd finite_low(const Box& b) {
  Eigen::VectorXd v = b.low;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i))) v(i) = std::isfinite(b.high(i)) ? std::min(-1.0, b.high(i) - 1.0) : -1.0;
  return v;
}
Eigen::VectorXd finite_high(const Box& b) {
  Eigen::VectorXd v = b.high;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i))) v(i) = std::isfinite(b.low(i)) ? std::max(1.0, b.low(i) + 1.0) : 1.0;
  return v;
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os << '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << format_real(v(i));
  os << ']';
  return os.str();
}

struct AllocationTally {
  long reset = 0, step = 0;
  std::size_t resets = 0, steps = 0;
};

class Runner {
 public:
  Runner(std::uint64_t seed, std::size_t steps, const AllocationCounter& counter)
      : seed_(seed), steps_(steps), counter_(counter) {}

  // Runs each lane's plan to its end (terminal or `steps` steps). With `allocations`, the
  // allocations of the environment's reset and step calls are counted (and nothing else).
  std::vector<Trajectory> run(Environment& env, const std::vector<LanePlan>& plans,
                              AllocationTally* allocations = nullptr) {
    const std::size_t lanes = env.lanes();
    if (plans.size() != lanes) throw std::logic_error("one plan per lane");
    const Box& abox = env.action_space();
    const auto na = static_cast<Eigen::Index>(abox.dim());
    const auto no = static_cast<Eigen::Index>(env.observation_space().dim());
    const Eigen::VectorXd lo = finite_low(abox), hi = finite_high(abox);
    const auto nl = static_cast<Eigen::Index>(lanes);
    Eigen::MatrixXd obs = Eigen::MatrixXd::Zero(no, nl), act(na, nl);
    std::vector<double> rewards(lanes, 0.0);
    std::vector<std::uint8_t> terminals(lanes, 0), active(lanes, 0), started(lanes, 0), done(lanes, 0);
    std::vector<std::size_t> taken(lanes, 0);
    std::vector<Rng> rngs(lanes, Rng(0)), action_rngs(lanes, Rng(0));
    std::vector<Trajectory> out(lanes);
    for (std::size_t k = 0; k < lanes; ++k) {
      out[k].label = plans[k].constant_action ? "corner " + vector_text(*plans[k].constant_action)
                                              : "episode " + std::to_string(plans[k].episode);
      out[k].observations.reserve(static_cast<std::size_t>(no) * (steps_ + 1));
      out[k].rewards.reserve(steps_);
      out[k].terminals.reserve(steps_);
    }
    auto measured = [&](long AllocationTally::*tally, std::size_t AllocationTally::*calls, auto&& call) {
      if (allocations) counter_.start();
      call();
      if (allocations) {
        allocations->*tally += counter_.stop();
        ++(allocations->*calls);
      }
    };
    for (std::size_t g = 0;; ++g) {
      bool pending = false;
      for (std::size_t k = 0; k < lanes; ++k) {
        if (!started[k] && g == plans[k].start_step) {
          rngs[k] = Rng::derive(seed_, 0, plans[k].episode, Rng::environment);
          action_rngs[k] = Rng::derive(seed_, 0, plans[k].episode, Rng::policy);
          double* o = obs.col(static_cast<Eigen::Index>(k)).data();
          measured(&AllocationTally::reset, &AllocationTally::resets, [&] { env.reset(k, rngs[k], o); });
          out[k].observations.insert(out[k].observations.end(), o, o + no);
          started[k] = 1;
        }
        if (!started[k]) pending = true;
        active[k] = started[k] && !done[k];
        const auto col = static_cast<Eigen::Index>(k);
        if (!active[k]) {
          // An environment must not read an inactive lane's action.
          act.col(col).setConstant(std::numeric_limits<double>::quiet_NaN());
        } else if (plans[k].constant_action) {
          act.col(col) = *plans[k].constant_action;
        } else {
          for (Eigen::Index i = 0; i < na; ++i) act(i, col) = action_rngs[k].uniform(lo(i), hi(i));
        }
      }
      bool any = false;
      for (std::size_t k = 0; k < lanes; ++k) any = any || active[k];
      if (!any) {
        if (!pending) break;
        continue;
      }
      measured(&AllocationTally::step, &AllocationTally::steps, [&] {
        env.step(act.data(), active.data(), rngs.data(), obs.data(), rewards.data(), terminals.data());
      });
      for (std::size_t k = 0; k < lanes; ++k) {
        if (!active[k]) continue;
        const double* o = obs.col(static_cast<Eigen::Index>(k)).data();
        out[k].observations.insert(out[k].observations.end(), o, o + no);
        out[k].rewards.push_back(rewards[k]);
        out[k].terminals.push_back(terminals[k]);
        if (terminals[k] || ++taken[k] >= steps_) done[k] = 1;
      }
    }
    return out;
  }

 private:
  std::uint64_t seed_;
  std::size_t steps_;
  AllocationCounter counter_;
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The first difference between two trajectories, or nothing.
std::optional<std::string> difference(const Trajectory& a, const Trajectory& b, std::size_t obs_dim) {
  if (a.rewards.size() != b.rewards.size())
    return "lasted " + count(a.rewards.size(), "step") + ", then " + std::to_string(b.rewards.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i)
    if (!same_bits(a.observations[i], b.observations[i])) {
      const std::size_t step = i / obs_dim;
      return std::string(step ? "step " + std::to_string(step) : "reset") + ": observation " +
             std::to_string(i % obs_dim) + " is " + format_real(a.observations[i]) + ", then " +
             format_real(b.observations[i]);
    }
  for (std::size_t t = 0; t < a.rewards.size(); ++t) {
    if (!same_bits(a.rewards[t], b.rewards[t]))
      return "step " + std::to_string(t + 1) + ": reward " + format_real(a.rewards[t]) + ", then " +
             format_real(b.rewards[t]);
    if (a.terminals[t] != b.terminals[t]) return "step " + std::to_string(t + 1) + ": terminal differs";
  }
  return std::nullopt;
}

std::string where(const Trajectory& t, std::size_t index, std::size_t dim) {
  const std::size_t step = index / dim;
  return t.label + (step ? ", step " + std::to_string(step) : ", reset");
}

}  // namespace

CheckResults check_environment(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const std::size_t steps = options.steps ? options.steps : 1;
  Runner runner(options.seed, steps, options.allocations);
  std::vector<Trajectory> seen;  // every trajectory recorded, for the finiteness checks
  Context one = test_context(Kind::environment);
  one.lanes = 1;
  std::size_t obs_dim = 0;
  Box obs_space;

  const char* determinism = "same seed, same trajectory";
  guarded_check(out, determinism, [&] {
    auto a = maker.make_as<Environment>(one), b = maker.make_as<Environment>(one);
    obs_dim = a->observation_space().dim();
    obs_space = a->observation_space();
    if (obs_dim == 0) obs_dim = 1;
    const auto first = runner.run(*a, {LanePlan{0, 0, {}}});
    const auto second = runner.run(*b, {LanePlan{0, 0, {}}});
    const auto reused = runner.run(*a, {LanePlan{0, 0, {}}});
    seen.insert(seen.end(), {first[0], second[0]});
    if (auto d = difference(first[0], second[0], obs_dim))
      out.push_back(failed(determinism, "two instances, episode 0: " + *d));
    else if (auto d2 = difference(first[0], reused[0], obs_dim))
      out.push_back(failed(determinism, "an instance reused for the same episode: " + *d2));
    else
      out.push_back(passed(determinism, "two instances and a reused one agree bit for bit over " +
                                            count(first[0].rewards.size(), "step")));
  });
  if (out.back().outcome == Outcome::fail) return out;

  const char* lanes_check = "lanes independent of each other and of the lane count";
  guarded_check(out, lanes_check, [&] {
    const std::size_t lanes = options.lanes < 2 ? 2 : options.lanes;
    Context many = one;
    many.lanes = lanes;
    auto multi = maker.make_as<Environment>(many);
    auto single = maker.make_as<Environment>(one);
    if (multi->lanes() != lanes)
      return out.push_back(failed(
          lanes_check, "made with " + count(lanes, "lane") + ", reports " + std::to_string(multi->lanes())));
    std::vector<LanePlan> forward, reversed;
    for (std::size_t k = 0; k < lanes; ++k) {
      forward.push_back({k + 1, 2 * k, {}});
      reversed.push_back({lanes - k, 3 * k, {}});
    }
    const auto batch = runner.run(*multi, forward);
    const auto batch_reversed = runner.run(*multi, reversed);
    for (std::size_t k = 0; k < lanes; ++k) {
      const auto reference = runner.run(*single, {LanePlan{k + 1, 0, {}}});
      seen.push_back(reference[0]);
      if (auto d = difference(reference[0], batch[k], obs_dim))
        return out.push_back(failed(lanes_check, "episode " + std::to_string(k + 1) +
                                                     " alone, then in lane " + std::to_string(k) + " of " +
                                                     std::to_string(lanes) + ": " + *d));
      if (auto d = difference(reference[0], batch_reversed[lanes - 1 - k], obs_dim))
        return out.push_back(failed(lanes_check, "episode " + std::to_string(k + 1) +
                                                     " alone, then in lane " + std::to_string(lanes - 1 - k) +
                                                     " of " + std::to_string(lanes) + ": " + *d));
    }
    out.push_back(passed(lanes_check, std::to_string(lanes) +
                                          " lanes started at different steps, in two orders, "
                                          "match the episodes run alone"));
  });

  // Counted by interposing malloc (the host's AllocationCounter), around the calls only.
  const char* step_allocation = "step() allocates nothing after warm-up";
  const char* reset_allocation = "reset() allocates nothing after warm-up";
  guarded_check(out, step_allocation, [&] {
    const AllocationCounter& counter = options.allocations;
    if (auto why = allocations_uncountable(counter, step_allocation)) {
      out.push_back(*why);
      return out.push_back(*allocations_uncountable(counter, reset_allocation));
    }
    Context two = one;
    two.lanes = 2;
    auto env = maker.make_as<Environment>(two);
    runner.run(*env, {{10, 0, {}}, {11, 1, {}}});  // warm-up: buffers sized, caches filled
    AllocationTally tally;
    runner.run(*env, {{12, 0, {}}, {13, 1, {}}}, &tally);
    const std::string steps_text = count(tally.steps, "step() call") + " (2 lanes) of a second episode";
    const std::string resets_text = count(tally.resets, "reset() call") + " after a first episode per lane";
    out.push_back(tally.step ? failed(step_allocation, count(tally.step, "allocation") + " in " + steps_text)
                             : passed(step_allocation, "0 allocations in " + steps_text));
    out.push_back(tally.reset
                      ? failed(reset_allocation, count(tally.reset, "allocation") + " in " + resets_text)
                      : passed(reset_allocation, "0 allocations in " + resets_text));
  });

  const char* finite_check = "outputs finite for actions in the box and at its corners";
  guarded_check(out, finite_check, [&] {
    auto env = maker.make_as<Environment>(one);
    const Box& abox = env->action_space();
    const Eigen::VectorXd lo = finite_low(abox), hi = finite_high(abox);
    const std::size_t na = abox.dim();
    std::vector<Eigen::VectorXd> corners;
    if (na <= 4) {
      for (std::size_t mask = 0; mask < (std::size_t{1} << na); ++mask) {
        Eigen::VectorXd c(static_cast<Eigen::Index>(na));
        for (std::size_t i = 0; i < na; ++i)
          c(static_cast<Eigen::Index>(i)) = (mask >> i) & 1 ? hi(i) : lo(i);
        corners.push_back(c);
      }
    } else {
      Rng rng = Rng::derive(options.seed, 1, 0, Rng::policy);
      for (int j = 0; j < 16; ++j) {
        Eigen::VectorXd c(static_cast<Eigen::Index>(na));
        for (std::size_t i = 0; i < na; ++i)
          c(static_cast<Eigen::Index>(i)) = rng.uniform() < 0.5 ? lo(i) : hi(i);
        corners.push_back(c);
      }
    }
    for (std::size_t j = 0; j < corners.size(); ++j) {
      auto t = runner.run(*env, {LanePlan{100 + j, 0, corners[j]}});
      seen.push_back(t[0]);
    }
    for (const auto& t : seen) {
      for (std::size_t i = 0; i < t.observations.size(); ++i)
        if (!std::isfinite(t.observations[i]))
          return out.push_back(failed(finite_check, where(t, i, obs_dim) + ": observation " +
                                                        std::to_string(i % obs_dim) + " is " +
                                                        format_real(t.observations[i])));
      for (std::size_t s = 0; s < t.rewards.size(); ++s)
        if (!std::isfinite(t.rewards[s]))
          return out.push_back(failed(finite_check, t.label + ", step " + std::to_string(s + 1) +
                                                        ": reward is " + format_real(t.rewards[s])));
    }
    out.push_back(passed(finite_check, count(seen.size(), "episode") + " (" + std::to_string(corners.size()) +
                                           " at corners of the action box) finite"));
  });

  const char* space_check = "observations within the declared space";
  guarded_check(out, space_check, [&] {
    const std::size_t dim = obs_space.dim();
    for (const auto& t : seen)
      for (std::size_t i = 0; i < t.observations.size(); ++i) {
        const auto j = static_cast<Eigen::Index>(i % (dim ? dim : 1));
        const double v = t.observations[i];
        if (dim == 0 || std::isnan(v)) continue;  // NaN is the finiteness check's
        if (v < obs_space.low(j) || v > obs_space.high(j))
          return out.push_back(failed(space_check, where(t, i, dim) + ": observation " + std::to_string(j) +
                                                       " = " + format_real(v) + " outside [" +
                                                       format_real(obs_space.low(j)) + ", " +
                                                       format_real(obs_space.high(j)) + "]"));
      }
    out.push_back(passed(space_check, "every observation of " + count(seen.size(), "episode")));
  });
  return out;
}

}  // namespace pois::conformance
