// Surrogate evaluations allocate nothing once their buffers exist: counted by replacing
// the global allocation functions in this executable only.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "a_pois.hpp"
#include "allocation_counter.hpp"
#include "p_pois.hpp"
#include "renyi_divergence.hpp"
#include "toy_problems.hpp"

// Eigen allocates with malloc, not operator new, so malloc itself is replaced (glibc
using pois::testing::count_allocations;

namespace {

TEST(Allocation, CounterSeesEigenAndNewAllocations) {
  EXPECT_GT(count_allocations([] {
              Eigen::VectorXd v = Eigen::VectorXd::Random(100);
              EXPECT_GT(v.size(), 0);
            }),
            0);
  EXPECT_GT(count_allocations([] { std::vector<double> v(100, 1.0); }), 0);
}

TEST(Allocation, PPoisSurrogateEvaluationsDoNotAllocate) {
  pois::Rng rng(71);
  auto nu = pois::testing::make_hyperpolicy(5);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  const Eigen::VectorXd rho = nu.initial_parameters(Eigen::VectorXd::Zero(5));
  const pois::Batch batch = pois::testing::parameter_batch(
      nu, rho, 100, [](const Eigen::VectorXd& t) { return -t.squaredNorm(); }, 0.1, rng);
  for (auto bound : {pois::BoundKind::max_d2, pois::BoundKind::std_ess}) {
    pois::PoisSettings s = pois::p_pois_defaults();
    s.bound = bound;
    pois::PPoisSurrogate f(nu, d2, s);
    f.prepare(rho, batch.parameters, batch.returns);
    Eigen::VectorXd x = rho, n(rho.size());
    x(0) += 0.1;
    pois::SurrogatePoint p;
    f.evaluate(x, p, pois::Derivatives::value_gradient_and_parts);  // sizes the point's vectors
    EXPECT_EQ(count_allocations([&] {
                for (int k = 0; k < 10; ++k) {
                  f.evaluate(x, p, pois::Derivatives::value_only);
                  f.evaluate(x, p, pois::Derivatives::value_and_gradient);
                  f.evaluate(x, p, pois::Derivatives::value_gradient_and_parts);
                  f.direction(x, p.gradient, n);
                }
              }),
              0);
  }
}

// Warms `f` up on `batch` at theta, then counts what value, gradient and natural-direction
// evaluations allocate.
long allocations_of_evaluations(pois::APoisSurrogate& f, const Eigen::VectorXd& theta,
                                const pois::Batch& batch) {
  f.prepare(theta, batch);
  Eigen::VectorXd x = theta, n(theta.size());
  x(0) += 0.1;
  pois::SurrogatePoint p;
  f.evaluate(x, p, pois::Derivatives::value_gradient_and_parts);
  f.direction(x, p.gradient, n);  // sizes the natural-gradient work buffers
  return count_allocations([&] {
    for (int k = 0; k < 5; ++k) {
      f.evaluate(x, p, pois::Derivatives::value_only);
      f.evaluate(x, p, pois::Derivatives::value_and_gradient);
      f.evaluate(x, p, pois::Derivatives::value_gradient_and_parts);
      f.direction(x, p.gradient, n);
    }
  });
}

TEST(Allocation, APoisSurrogateEvaluationsDoNotAllocate) {
  pois::Rng rng(72);
  auto policy = pois::testing::make_policy(3, 2, true);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const pois::Batch batch =
      pois::testing::action_batch(policy, theta, Eigen::MatrixXd::Ones(2, 3), 30, 5, rng);
  for (bool natural : {false, true}) {
    pois::PoisSettings s = pois::a_pois_defaults();
    s.natural_gradient = natural;
    pois::APoisSurrogate f(policy, d2, s);
    EXPECT_EQ(allocations_of_evaluations(f, theta, batch), 0) << "natural " << natural;
  }
}

// The same on a batch of several chunks split over two workers, each chunk with its own
// policy instance: the pool hands work over without allocating either.
TEST(Allocation, ParallelAPoisSurrogateEvaluationsDoNotAllocate) {
  pois::Rng rng(73);
  auto policy = pois::testing::make_policy(3, 2, true);
  pois::gaussian_plugin::RenyiDivergence d2(2.0);
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const pois::Batch batch =
      pois::testing::action_batch(policy, theta, Eigen::MatrixXd::Ones(2, 3), 150, 80, rng);
  ASSERT_GT(batch.timesteps(), 2 * static_cast<std::size_t>(pois::ParallelPolicy::default_chunk_columns));
  pois::WorkerPool pool(2);
  const auto factory = [] {
    return std::make_shared<pois::gaussian_plugin::LinearPolicy>(pois::testing::linear_policy_params(true),
                                                                 pois::testing::spaces(3, 2));
  };
  pois::PoisSettings s = pois::a_pois_defaults();
  s.natural_gradient = true;
  pois::APoisSurrogate f(policy, d2, s, factory, &pool);
  EXPECT_EQ(allocations_of_evaluations(f, theta, batch), 0);
}

}  // namespace
