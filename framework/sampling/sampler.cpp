#include "sampling/sampler.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"

namespace pois {

namespace {
constexpr std::size_t no_episode = static_cast<std::size_t>(-1);
}

// Everything one thread needs, allocated once.
struct Sampler::Worker {
  std::shared_ptr<Environment> environment;
  std::unique_ptr<Actor> actor;
  Eigen::MatrixXd observations, actions;  // O x K, A x K
  Eigen::VectorXd rewards;
  std::vector<std::uint8_t> active, terminals;
  std::vector<Rng> environment_rngs, policy_rngs;
  std::vector<std::size_t> episode, t;
  std::vector<double> discount, ret, undiscounted;
};

Sampler::Sampler(const SamplerSettings& settings, const EnvironmentFactory& make_environment,
                 const ActorFactory& make_actor, WorkerPool& pool)
    : settings_(settings), pool_(pool) {
  if (settings_.episodes == 0 || settings_.horizon == 0) throw std::invalid_argument("sampler: empty batch");
  const std::size_t workers = std::min(pool.size(), settings_.episodes);
  settings_.lanes = std::max<std::size_t>(1, settings_.lanes);
  for (std::size_t i = 0; i < workers; ++i) {
    auto w = std::make_unique<Worker>();
    w->environment = make_environment(settings_.lanes);
    const std::size_t k = w->environment->lanes();
    if (k != settings_.lanes)
      throw std::runtime_error("environment made a different number of lanes than asked");
    w->actor = make_actor(k);
    observation_dim_ = w->environment->observation_space().dim();
    action_dim_ = w->environment->action_space().dim();
    parameter_dim_ = w->actor->episode_parameter_dim();
    const auto K = static_cast<Eigen::Index>(k);
    w->observations = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(observation_dim_), K);
    w->actions = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(action_dim_), K);
    w->rewards = Eigen::VectorXd::Zero(K);
    w->active.assign(k, 0);
    w->terminals.assign(k, 0);
    w->environment_rngs.resize(k);
    w->policy_rngs.resize(k);
    w->episode.assign(k, no_episode);
    w->t.assign(k, 0);
    w->discount.assign(k, 1.0);
    w->ret.assign(k, 0.0);
    w->undiscounted.assign(k, 0.0);
    workers_.push_back(std::move(w));
  }
  const auto N = static_cast<Eigen::Index>(settings_.episodes);
  const auto H = static_cast<Eigen::Index>(settings_.horizon);
  if (settings_.record_steps) {
    slot_observations_.resize(static_cast<Eigen::Index>(observation_dim_), N * H);
    slot_actions_.resize(static_cast<Eigen::Index>(action_dim_), N * H);
    slot_rewards_.resize(N * H);
  }
  slot_parameters_.resize(static_cast<Eigen::Index>(parameter_dim_), N);
  slot_returns_.resize(N);
  slot_undiscounted_.resize(N);
  slot_lengths_.assign(settings_.episodes, 0);
  slot_terminated_.assign(settings_.episodes, 0);
}

Sampler::~Sampler() = default;

void Sampler::collect(std::uint64_t iteration, const Eigen::VectorXd& x, Batch& batch) {
  iteration_ = iteration;
  const std::size_t N = settings_.episodes, H = settings_.horizon;
  BatchLayout mine;
  mine.first_episode = 0;
  mine.last_episode = N;
  if (communicator_) mine = batch_layout(N, communicator_->rank(), communicator_->size());
  next_episode_.store(mine.first_episode);
  last_episode_ = mine.last_episode;
  const auto sample = [&] {
    for (auto& w : workers_) w->actor->prepare(x);
    pool_.run([this](std::size_t index) {
      if (index >= workers_.size()) return;
      try {
        work(*workers_[index]);
      } catch (...) {
        next_episode_.store(last_episode_);  // the others stop taking episodes
        throw;
      }
    });
  };
  if (!communicator_) {
    sample();
  } else {
    std::string error;
    try {
      sample();
    } catch (const std::exception& e) {
      error = e.what();
    }
    const auto t0 = std::chrono::steady_clock::now();
    agree(*communicator_, error);  // throws RankFailure on every rank if one failed
    exchange(mine.first_episode, mine.last_episode);
    exchange_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Episodes back to back, in index order.
  batch.offsets.resize(N + 1);
  batch.offsets[0] = 0;
  for (std::size_t i = 0; i < N; ++i) batch.offsets[i + 1] = batch.offsets[i] + slot_lengths_[i];
  const auto T = static_cast<Eigen::Index>(batch.offsets[N]);
  const bool local_steps = communicator_ && !exchange_steps_;
  if (settings_.record_steps) {
    batch.observations.resize(static_cast<Eigen::Index>(observation_dim_), T);
    batch.actions.resize(static_cast<Eigen::Index>(action_dim_), T);
    batch.rewards.resize(T);
    for (std::size_t i = 0; i < N; ++i) {
      const auto from = static_cast<Eigen::Index>(i * H), to = static_cast<Eigen::Index>(batch.offsets[i]);
      const auto len = static_cast<Eigen::Index>(slot_lengths_[i]);
      if (local_steps && (i < mine.first_episode || i >= mine.last_episode)) {
        // Another rank's steps: quiet NaN, so that an algorithm reading one (it must not)
        // poisons its result and the distributed tests see it.
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        batch.observations.middleCols(to, len).setConstant(nan);
        batch.actions.middleCols(to, len).setConstant(nan);
        batch.rewards.segment(to, len).setConstant(nan);
        continue;
      }
      batch.observations.middleCols(to, len) = slot_observations_.middleCols(from, len);
      batch.actions.middleCols(to, len) = slot_actions_.middleCols(from, len);
      batch.rewards.segment(to, len) = slot_rewards_.segment(from, len);
    }
  } else {
    batch.observations.resize(static_cast<Eigen::Index>(observation_dim_), 0);
    batch.actions.resize(static_cast<Eigen::Index>(action_dim_), 0);
    batch.rewards.resize(0);
  }
  batch.parameters = slot_parameters_;
  batch.returns = slot_returns_;
  batch.undiscounted_returns = slot_undiscounted_;
  batch.terminated = slot_terminated_;
  batch.local_first = local_steps ? mine.first_episode : 0;
  batch.local_last = local_steps ? mine.last_episode : N;
}

// Per episode: length, return, undiscounted return, terminated, parameters, then (when
// steps are recorded) its observations, actions and rewards. Every rank unpacks the
// others' episodes into its slots: the same slots one process fills.
void Sampler::exchange(std::size_t first, std::size_t last) {
  const std::size_t H = settings_.horizon, O = observation_dim_, A = action_dim_, P = parameter_dim_;
  const bool record = settings_.record_steps && exchange_steps_;
  send_.clear();
  for (std::size_t i = first; i < last; ++i) {
    const auto ie = static_cast<Eigen::Index>(i);
    const std::size_t len = slot_lengths_[i];
    send_.insert(send_.end(), {static_cast<double>(len), slot_returns_(ie), slot_undiscounted_(ie),
                               static_cast<double>(slot_terminated_[i])});
    const double* p = slot_parameters_.col(ie).data();
    send_.insert(send_.end(), p, p + P);
    if (!record) continue;
    const auto from = static_cast<Eigen::Index>(i * H);
    const double* o = slot_observations_.col(from).data();
    send_.insert(send_.end(), o, o + O * len);
    const double* a = slot_actions_.col(from).data();
    send_.insert(send_.end(), a, a + A * len);
    const double* r = slot_rewards_.data() + from;
    send_.insert(send_.end(), r, r + len);
  }
  exchange_bytes_ = send_.size() * sizeof(double);
  communicator_->all_gather(send_, receive_, counts_);
  const double* in = receive_.data();
  for (int rank = 0; rank < communicator_->size(); ++rank) {
    const BatchLayout theirs = batch_layout(settings_.episodes, rank, communicator_->size());
    const double* end = in + counts_[static_cast<std::size_t>(rank)];
    for (std::size_t i = theirs.first_episode; i < theirs.last_episode; ++i) {
      if (in + 4 + P > end)
        throw std::runtime_error("sampler: rank " + std::to_string(rank) + " sent a short batch");
      const auto ie = static_cast<Eigen::Index>(i);
      const auto len = static_cast<std::size_t>(in[0]);
      if (len > H)
        throw std::runtime_error("sampler: rank " + std::to_string(rank) + " sent a bad episode length");
      slot_lengths_[i] = len;
      slot_returns_(ie) = in[1];
      slot_undiscounted_(ie) = in[2];
      slot_terminated_[i] = static_cast<std::uint8_t>(in[3]);
      std::copy(in + 4, in + 4 + P, slot_parameters_.col(ie).data());
      in += 4 + P;
      if (!record) continue;
      if (in + (O + A + 1) * len > end)
        throw std::runtime_error("sampler: rank " + std::to_string(rank) + " sent a short batch");
      const auto to = static_cast<Eigen::Index>(i * H);
      std::copy(in, in + O * len, slot_observations_.col(to).data());
      in += O * len;
      std::copy(in, in + A * len, slot_actions_.col(to).data());
      in += A * len;
      std::copy(in, in + len, slot_rewards_.data() + to);
      in += len;
    }
    if (in != end) throw std::runtime_error("sampler: rank " + std::to_string(rank) + " sent a long batch");
  }
}

void Sampler::work(Worker& w) {
  Environment& env = *w.environment;
  Actor& actor = *w.actor;
  const std::size_t K = env.lanes(), N = last_episode_, H = settings_.horizon;
  const bool record = settings_.record_steps;
  const double gamma = settings_.gamma;

  // A component's error names the episode it happened in: lane `lane`'s, when known,
  // else those of every active lane (a controller or policy evaluates them together).
  auto in_episodes = [&](const ComponentError& e, std::optional<std::size_t> lane) {
    if (lane && *lane < K && w.episode[*lane] != no_episode)
      return e.within("episode " + std::to_string(w.episode[*lane]));
    std::string list;
    std::size_t n = 0;
    for (std::size_t k = 0; k < K; ++k)
      if (w.active[k]) list += (n++ ? ", " : "") + std::to_string(w.episode[k]);
    return e.within(n == 1 ? "episode " + list : "one of episodes " + list + " (stepped together)");
  };

  auto start_episode = [&](std::size_t k) {
    const std::size_t i = next_episode_.fetch_add(1);
    if (i >= N) {
      w.active[k] = 0;
      w.episode[k] = no_episode;
      return false;
    }
    w.episode[k] = i;
    w.t[k] = 0;
    w.discount[k] = 1.0;
    w.ret[k] = 0.0;
    w.undiscounted[k] = 0.0;
    w.active[k] = 1;
    w.environment_rngs[k] = Rng::derive(settings_.seed, iteration_, i, Rng::environment);
    w.policy_rngs[k] = Rng::derive(settings_.seed, iteration_, i, Rng::policy);
    // Antithetic pairs: episode 2k+1 redraws episode 2k's parameters and mirrors them.
    const bool mirror = settings_.antithetic && i % 2 == 1;
    Rng parameter_rng = Rng::derive(settings_.seed, iteration_, mirror ? i - 1 : i, Rng::parameters);
    try {
      actor.begin_episode(
          k, parameter_rng,
          parameter_dim_ ? slot_parameters_.col(static_cast<Eigen::Index>(i)).data() : nullptr, mirror);
      env.reset(k, w.environment_rngs[k], w.observations.col(static_cast<Eigen::Index>(k)).data());
    } catch (const ComponentError& e) {
      throw in_episodes(e, k);
    }
    return true;
  };

  std::size_t active = 0;
  for (std::size_t k = 0; k < K; ++k) active += start_episode(k) ? 1 : 0;
  while (active > 0) {
    if (record) {
      for (std::size_t k = 0; k < K; ++k)
        if (w.active[k])
          slot_observations_.col(static_cast<Eigen::Index>(w.episode[k] * H + w.t[k])) =
              w.observations.col(static_cast<Eigen::Index>(k));
    }
    try {
      actor.act(w.observations, w.policy_rngs.data(), w.actions);
    } catch (const ComponentError& e) {
      throw in_episodes(e, std::nullopt);
    }
    if (record) {
      for (std::size_t k = 0; k < K; ++k)
        if (w.active[k])
          slot_actions_.col(static_cast<Eigen::Index>(w.episode[k] * H + w.t[k])) =
              w.actions.col(static_cast<Eigen::Index>(k));
    }
    try {
      env.step(w.actions.data(), w.active.data(), w.environment_rngs.data(), w.observations.data(),
               w.rewards.data(), w.terminals.data());
    } catch (const ComponentError& e) {
      throw in_episodes(e, e.lane());
    }
    for (std::size_t k = 0; k < K; ++k) {
      if (!w.active[k]) continue;
      const double r = w.rewards[static_cast<Eigen::Index>(k)];
      const std::size_t i = w.episode[k];
      if (record) slot_rewards_[static_cast<Eigen::Index>(i * H + w.t[k])] = r;
      w.ret[k] += w.discount[k] * r;
      w.undiscounted[k] += r;
      w.discount[k] *= gamma;
      ++w.t[k];
      const bool terminal = w.terminals[k] != 0;
      if (terminal || w.t[k] >= H) {
        const auto ie = static_cast<Eigen::Index>(i);
        slot_lengths_[i] = w.t[k];
        slot_returns_[ie] = w.ret[k];
        slot_undiscounted_[ie] = w.undiscounted[k];
        slot_terminated_[i] = terminal ? 1 : 0;
        if (!start_episode(k)) --active;
      }
    }
  }
}

}  // namespace pois
