#include "run/batch_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/count.hpp"
#include "pois/policy.hpp"

namespace pois {

namespace {

std::string bytes_text(double bytes) {
  static const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, bytes >= 1e4 ? "%.3g %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace

double estimate_batch_bytes(const BatchShape& s) {
  const double n = static_cast<double>(s.episodes), h = static_cast<double>(s.horizon);
  const double o = static_cast<double>(s.observation_dim), a = static_cast<double>(s.action_dim);
  const double p = static_cast<double>(s.parameters);
  double doubles = 0.0;
  if (s.record_steps) {
    const double steps = n * h;
    // Sampler slots and the batch: observation, action, reward per step, twice. The
    // A-POIS surrogate: four 2A x T matrices (distributions, divergence gradient,
    // upstream) and two T vectors; per-chunk gradients (2048 steps a chunk).
    doubles += steps * (2.0 * (o + a + 1.0) + 8.0 * a + 2.0) + p * std::ceil(steps / 2048.0);
    // Per-episode scores of the estimated Fisher, P x N.
    doubles += p * n;
  } else {
    // Each episode's sampled controller parameters, in the sampler's slots and the batch.
    doubles += 2.0 * n * p;
  }
  // Per-episode returns, lengths, weights and coefficients; per-parameter vectors of the
  // algorithm and hyperpolicy (parameters, gradients, directions, Fisher diagonal).
  doubles += 16.0 * n + 16.0 * p;
  return 8.0 * doubles;
}

double memory_limit_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double limit = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    limit =
        limit > 0.0 ? std::min(limit, static_cast<double>(rl.rlim_cur)) : static_cast<double>(rl.rlim_cur);
  return limit;
}

void check_batch_budget(const ResolvedManifest& m, const Context& policy_context,
                        const ComponentChoice& choice, const Component& policy) {
  BatchShape shape;
  shape.episodes = static_cast<std::size_t>(m.run.episodes);
  shape.horizon = static_cast<std::size_t>(m.run.horizon);
  shape.observation_dim = policy_context.observation_space.dim();
  shape.action_dim = policy_context.action_space.dim();
  shape.record_steps = m.algorithm->behaviour == Behaviour::action_based;
  shape.parameters = choice.info->kind == Kind::action_policy
                         ? static_cast<const ActionPolicy&>(policy).parameter_count()
                         : static_cast<const Controller&>(policy).parameter_count();
  const double need = estimate_batch_bytes(shape), limit = memory_limit_bytes();
  if (!(limit > 0.0) || need <= limit) return;

  const std::string have = "; this machine has " + bytes_text(limit);
  // Within the limit but for the parameters: the policy's size is at fault.
  BatchShape without_parameters = shape;
  without_parameters.parameters = 0;
  if (estimate_batch_bytes(without_parameters) <= limit)
    throw InputError(choice.where, "[" + choice.slot + "] " + choice.plugin + "/" + choice.component +
                                       " has " + std::to_string(shape.parameters) +
                                       " parameters; with run.episodes = " + std::to_string(m.run.episodes) +
                                       " a batch would need about " + bytes_text(need) + have +
                                       " (make the policy smaller)");

  auto where_of = [&](const char* key) -> const SourceLocation* {
    auto it = m.run_keys.find(key);
    return it == m.run_keys.end() ? nullptr : &it->second;
  };
  std::string sizes = "run.episodes = " + std::to_string(m.run.episodes);
  if (shape.record_steps)
    sizes += " x run.horizon = " + count(m.run.horizon, "step") + " of " +
             std::to_string(shape.observation_dim) + " observation and " + std::to_string(shape.action_dim) +
             " action values";
  else
    sizes += " x " + std::to_string(shape.parameters) + " controller parameters";
  const SourceLocation* at = where_of("episodes");
  if (!at && shape.record_steps) at = where_of("horizon");
  throw InputError(at ? *at : m.run_where, "a batch of " + sizes + " needs about " + bytes_text(need) + have +
                                               " (lower run.episodes" +
                                               (shape.record_steps ? " or run.horizon" : "") + ")");
}

}  // namespace pois
