// Deep policies: the batched network against plain Eigen matrix-matrix code of the same
// layer sizes, and one deep A-POIS iteration (N = 100, H = 500) split into sampling and
// the offline phase. Plugins come from POIS_PLUGIN_PATH, else the build's plugin directory:
//   build/tests/benchmarks/deep_benchmark
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <memory>
#include <pois/component.hpp>
#include <pois/rng.hpp>
#include <string>
#include <vector>

#include "manifest/document.hpp"
#include "manifest/resolve.hpp"
#include "mlp_policy.hpp"
#include "registry/registry.hpp"
#include "run/experiment.hpp"
#include "vector_tanh.hpp"

namespace {

using pois::gaussian_plugin::MlpPolicy;

constexpr int obs_dim = 4;
const std::vector<int> layer_sizes = {obs_dim, 100, 50, 25, 1};

pois::Context spaces() {
  pois::Context c;
  c.observation_space = pois::Box::unbounded(obs_dim);
  c.action_space = pois::Box::symmetric(1, 1.0);
  return c;
}

// The same network written directly with Eigen matrix-matrix products: Z = W A + b,
// tanh on hidden layers; backward dW = delta A^T, db = sum delta, delta' = W^T delta * g'.
struct PlainEigenMlp {
  std::vector<Eigen::MatrixXd> w;
  std::vector<Eigen::VectorXd> b;
  std::vector<Eigen::MatrixXd> a;  // a[0] = input, a[l+1] = layer l's output
  std::vector<Eigen::MatrixXd> gw;
  std::vector<Eigen::VectorXd> gb;
  Eigen::MatrixXd delta, next;

  PlainEigenMlp(Eigen::Index t) {
    pois::Rng rng(1);
    for (std::size_t l = 0; l + 1 < layer_sizes.size(); ++l) {
      Eigen::MatrixXd m(layer_sizes[l + 1], layer_sizes[l]);
      for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-0.3, 0.3);
      w.push_back(m);
      b.push_back(Eigen::VectorXd::Zero(layer_sizes[l + 1]));
      gw.push_back(Eigen::MatrixXd::Zero(m.rows(), m.cols()));
      gb.push_back(Eigen::VectorXd::Zero(m.rows()));
    }
    for (int s : layer_sizes) a.push_back(Eigen::MatrixXd(s, t));
  }
  void forward(const Eigen::MatrixXd& x) {
    a[0] = x.cwiseMax(-5.0).cwiseMin(5.0);
    for (std::size_t l = 0; l < w.size(); ++l) {
      a[l + 1].noalias() = w[l] * a[l];
      a[l + 1].colwise() += b[l];
      if (l + 1 < w.size()) a[l + 1] = a[l + 1].array().tanh();
    }
  }
  void backward(const Eigen::MatrixXd& upstream) {
    delta = upstream;
    for (std::size_t l = w.size(); l-- > 0;) {
      gw[l].noalias() += delta * a[l].transpose();
      gb[l] += delta.rowwise().sum();
      if (l == 0) break;
      next.noalias() = w[l].transpose() * delta;
      delta = next.array() * (1.0 - a[l].array().square());
    }
  }
};

void BM_PlainEigenForward(benchmark::State& state) {
  const Eigen::Index t = state.range(0);
  PlainEigenMlp net(t);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(obs_dim, t);
  for (auto _ : state) {
    net.forward(x);
    benchmark::DoNotOptimize(net.a.back().data());
  }
  state.SetItemsProcessed(state.iterations() * t);
}

void BM_MlpPolicyForward(benchmark::State& state) {
  const Eigen::Index t = state.range(0);
  MlpPolicy policy(pois::Params::defaults(MlpPolicy::schema()), spaces());
  pois::Rng rng(1);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(obs_dim, t);
  Eigen::MatrixXd dist(2, t);
  for (auto _ : state) {
    policy.forward(theta, x, dist);
    benchmark::DoNotOptimize(dist.data());
  }
  state.SetItemsProcessed(state.iterations() * t);
}

void BM_PlainEigenForwardBackward(benchmark::State& state) {
  const Eigen::Index t = state.range(0);
  PlainEigenMlp net(t);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(obs_dim, t);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Random(1, t);
  for (auto _ : state) {
    net.forward(x);
    net.backward(u);
    benchmark::DoNotOptimize(net.gw[0].data());
  }
  state.SetItemsProcessed(state.iterations() * t);
}

// forward() then backward() at the same point, as an offline-phase evaluation with
// gradient: the same work as the plain version above.
void BM_MlpPolicyForwardBackward(benchmark::State& state) {
  const Eigen::Index t = state.range(0);
  MlpPolicy policy(pois::Params::defaults(MlpPolicy::schema()), spaces());
  pois::Rng rng(1);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(obs_dim, t);
  const Eigen::MatrixXd u = Eigen::MatrixXd::Random(2, t);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
  Eigen::MatrixXd dist(2, t);
  for (auto _ : state) {
    policy.forward(theta, x, dist);
    policy.backward(theta, x, u, g);  // reuses the forward pass, as in the offline phase
    benchmark::DoNotOptimize(g.data());
  }
  state.SetItemsProcessed(state.iterations() * t);
}

// Lane-sized calls as the sampler makes them (16 lanes).
void BM_MlpPolicyForwardLanes(benchmark::State& state) {
  MlpPolicy policy(pois::Params::defaults(MlpPolicy::schema()), spaces());
  pois::Rng rng(1);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(obs_dim, 16);
  Eigen::MatrixXd dist(2, 16);
  for (auto _ : state) {
    policy.forward(theta, x, dist);
    benchmark::DoNotOptimize(dist.data());
  }
  state.SetItemsProcessed(state.iterations() * 16);
}

// The forward pass's tanh calls at T = 50000 (175 hidden units x 50000 states): std::tanh
// one by one against the network's vectorised tanh (vector_tanh.hpp), same inputs.
std::vector<double> tanh_inputs() {
  pois::Rng rng(3);
  std::vector<double> x(175 * 50000);
  for (double& v : x) v = 2.0 * rng.normal();
  return x;
}

void BM_StdTanh(benchmark::State& state) {
  std::vector<double> x = tanh_inputs(), y(x.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = std::tanh(x[i]);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(x.size()));
}

void BM_VectorTanh(benchmark::State& state) {
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr std::size_t lanes = Eigen::internal::packet_traits<double>::size;
  std::vector<double> x = tanh_inputs(), y(x.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); i += lanes)
      Eigen::internal::pstoreu(&y[i],
                               pois::gaussian_plugin::vector_tanh(Eigen::internal::ploadu<Packet>(&x[i])));
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(x.size()));
}

BENCHMARK(BM_StdTanh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VectorTanh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainEigenForward)->Arg(500)->Arg(50000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MlpPolicyForward)->Arg(500)->Arg(50000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlainEigenForwardBackward)->Arg(500)->Arg(50000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MlpPolicyForwardBackward)->Arg(500)->Arg(50000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MlpPolicyForwardLanes)->Unit(benchmark::kMicrosecond);

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One deep A-POIS iteration of apps/manifests/paper/cartpole-apois-deep.toml (Box2D
// cart-pole, N = 100, H = 500), on 1 or 2 threads: sampling and the offline phase (20
// iterations at most) timed apart.
// full_length = 1: the pole may fall without ending the episode (limits at their largest
// values), so every episode has H = 500 steps and the batch T = 50000 states, the size of
// a batch once the policy balances.
void BM_DeepAPoisIteration(benchmark::State& state) {
  auto doc = pois::ManifestDocument::parse_file(POIS_DEEP_APOIS_MANIFEST);
  doc.apply_override("run.threads=" + std::to_string(state.range(1)));
  if (state.range(0) == 1) {
    doc.apply_override("environment.x_limit=100.0");
    doc.apply_override("environment.angle_limit=3.14159");
  }
  pois::Registry registry(pois::plugin_directories(doc));
  const pois::ResolvedManifest resolved = pois::resolve_manifest(doc, registry);
  pois::Experiment experiment(resolved);
  pois::Batch& batch = experiment.batch();
  std::uint64_t iteration = 0;
  double sample_s = 0, offline_s = 0, offline_cpu_s = 0, steps = 0, evaluations = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    experiment.sampler().collect(iteration++, experiment.algorithm().parameters(), batch);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_seconds();
    const pois::IterationReport r = experiment.algorithm().update(batch);
    const double c2 = thread_cpu_seconds();
    const auto t2 = std::chrono::steady_clock::now();
    sample_s += std::chrono::duration<double>(t1 - t0).count();
    offline_s += std::chrono::duration<double>(t2 - t1).count();
    offline_cpu_s += c2 - c1;
    steps += static_cast<double>(batch.timesteps());
    evaluations += r.evaluations;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sample_s"] = sample_s / n;
  state.counters["offline_s"] = offline_s / n;
  // The calling thread's CPU time: the whole offline phase with one thread (what a loaded
  // machine inflates least), the calling worker's share with more.
  state.counters["offline_cpu_s"] = offline_cpu_s / n;
  state.counters["timesteps"] = steps / n;
  state.counters["evaluations"] = evaluations / n;
}
BENCHMARK(BM_DeepAPoisIteration)
    ->ArgNames({"full_length", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DeepAPoisIteration)
    ->ArgNames({"full_length", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
