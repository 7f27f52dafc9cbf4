// The deep components: back-propagation against central finite differences, per-column
// bit stability of the forward pass, the controller's lanes, layout, groups, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>
#include <pois/component.hpp>
#include <pois/rng.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "finite_difference.hpp"
#include "mlp.hpp"
#include "mlp_controller.hpp"
#include "mlp_policy.hpp"
#include "spaces.hpp"

namespace {

using pois::gaussian_plugin::Activation;
using pois::gaussian_plugin::Mlp;
using pois::gaussian_plugin::MlpController;
using pois::gaussian_plugin::MlpPolicy;

using pois::testing::spaces;

template <class T>
pois::Params params(std::vector<double> hidden, const std::string& activation) {
  pois::Params p = pois::Params::defaults(T::schema());
  p.set("hidden", std::move(hidden));
  p.set("activation", activation);
  return p;
}

Eigen::MatrixXd random_matrix(pois::Rng& rng, Eigen::Index r, Eigen::Index c, double scale = 1.0) {
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * rng.normal();
  return m;
}

bool bitwise_equal(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double x = a(i, j), y = b(i, j);
      if (std::memcmp(&x, &y, sizeof(double)) != 0) return false;
    }
  return true;
}

// Plain loops: out = W_L g(... g(W_0 x + b_0) ...) + b_L.
Eigen::VectorXd reference_forward(const std::vector<std::size_t>& sizes, Activation act,
                                  const Eigen::VectorXd& theta, const Eigen::VectorXd& x) {
  Eigen::VectorXd a = x;
  std::size_t off = 0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const auto in = static_cast<Eigen::Index>(sizes[l]), out = static_cast<Eigen::Index>(sizes[l + 1]);
    Eigen::VectorXd z(out);
    for (Eigen::Index i = 0; i < out; ++i) {
      double s = theta(static_cast<Eigen::Index>(off) + out * in + i);
      for (Eigen::Index k = 0; k < in; ++k) s += theta(static_cast<Eigen::Index>(off) + i + out * k) * a(k);
      const bool hidden = l + 2 < sizes.size();
      if (hidden && act == Activation::tanh) s = std::tanh(s);
      if (hidden && act == Activation::relu) s = s > 0 ? s : 0;
      z(i) = s;
    }
    off += static_cast<std::size_t>(out * in + out);
    a = z;
  }
  return a;
}

struct NetworkCase {
  std::vector<std::size_t> hidden;
  Activation activation;
  const char* name;
};

const NetworkCase cases[] = {
    {{}, Activation::tanh, "linear"},
    {{7}, Activation::tanh, "tanh-7"},
    {{9, 5, 3}, Activation::tanh, "tanh-9-5-3"},
    {{6, 4}, Activation::relu, "relu-6-4"},
    {{5, 5}, Activation::identity, "identity-5-5"},
};

TEST(Mlp, ForwardMatchesPlainLoops) {
  pois::Rng rng(11);
  for (const auto& c : cases) {
    Mlp net(3, c.hidden, 2, c.activation);
    Eigen::VectorXd theta = random_matrix(rng, static_cast<Eigen::Index>(net.parameter_count()), 1, 0.7);
    const Eigen::MatrixXd x = random_matrix(rng, 3, 9);
    Eigen::MatrixXd out(2, 9);
    net.forward(theta.data(), x, out);
    for (Eigen::Index t = 0; t < 9; ++t) {
      const Eigen::VectorXd ref = reference_forward(net.sizes(), c.activation, theta, x.col(t));
      EXPECT_LT((out.col(t) - ref).norm(), 1e-12 * (1.0 + ref.norm())) << c.name;
    }
  }
}

TEST(Mlp, BackwardMatchesFiniteDifferences) {
  pois::Rng rng(12);
  for (const auto& c : cases) {
    for (int trial = 0; trial < 3; ++trial) {
      Mlp net(4, c.hidden, 3, c.activation);
      const Eigen::VectorXd theta =
          random_matrix(rng, static_cast<Eigen::Index>(net.parameter_count()), 1, 0.6);
      const Eigen::MatrixXd x = random_matrix(rng, 4, 6);
      const Eigen::MatrixXd u = random_matrix(rng, 3, 6);
      Eigen::MatrixXd out(3, 6);
      // loss(theta) = sum_t u_t . out_t
      const auto loss = [&](const Eigen::VectorXd& th) {
        net.forward(th.data(), x, out);
        return u.cwiseProduct(out).sum();
      };
      Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
      net.forward(theta.data(), x, out);
      net.backward(theta.data(), x, u, g.data());
      const Eigen::VectorXd fd = pois::testing::central_difference(loss, theta, 1e-6);
      EXPECT_LT(pois::testing::relative_error(g, fd), 1e-5) << c.name << " trial " << trial;
    }
  }
}

TEST(MlpPolicy, BackwardMatchesFiniteDifferences) {
  pois::Rng rng(13);
  for (const char* act : {"tanh", "relu", "identity"}) {
    MlpPolicy policy(params<MlpPolicy>({8, 6}, act), spaces(5, 2));
    const auto p = static_cast<Eigen::Index>(policy.parameter_count());
    Eigen::VectorXd theta = policy.initial_parameters(rng);
    theta.tail(2) << -0.3, 0.2;
    // Observations beyond the clip exercise the clipped inputs.
    const Eigen::MatrixXd s = random_matrix(rng, 5, 11, 3.0);
    const Eigen::MatrixXd u = random_matrix(rng, 4, 11);
    Eigen::MatrixXd dist(4, 11);
    const auto loss = [&](const Eigen::VectorXd& th) {
      policy.forward(th, s, dist);
      return u.cwiseProduct(dist).sum();
    };
    Eigen::VectorXd g = Eigen::VectorXd::Constant(p, 0.5);  // backward adds to what is there
    policy.backward(theta, s, u, g);
    g.array() -= 0.5;
    const Eigen::VectorXd fd = pois::testing::central_difference(loss, theta, 1e-6);
    EXPECT_LT(pois::testing::relative_error(g, fd), 1e-5) << act;
  }
}

// backward() reuses the last forward pass only for the same theta and the same states.
TEST(MlpPolicy, BackwardAfterForwardOnOtherStatesOrThetaRecomputes) {
  pois::Rng rng(17);
  MlpPolicy policy(params<MlpPolicy>({6, 5}, "tanh"), spaces(3, 1));
  MlpPolicy fresh(params<MlpPolicy>({6, 5}, "tanh"), spaces(3, 1));
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  Eigen::VectorXd other = theta;
  other(0) += 0.25;
  const Eigen::MatrixXd s1 = random_matrix(rng, 3, 8), s2 = random_matrix(rng, 3, 8);
  const Eigen::MatrixXd u = random_matrix(rng, 2, 8);
  Eigen::MatrixXd dist(2, 8);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(theta.size());
  fresh.backward(theta, s2, u, expected);
  for (int variant = 0; variant < 3; ++variant) {
    if (variant == 0) policy.forward(theta, s1, dist);  // other states
    if (variant == 1) policy.forward(other, s2, dist);  // other theta
    if (variant == 2) policy.forward(theta, s2, dist);  // the same: reused
    Eigen::VectorXd g = Eigen::VectorXd::Zero(theta.size());
    policy.backward(theta, s2, u, g);
    EXPECT_LT((g - expected).norm(), 1e-12 * expected.norm()) << "variant " << variant;
  }
}

TEST(MlpPolicy, DistributionRowsAreMeanOfClippedStateAndLogStd) {
  pois::Rng rng(14);
  pois::Params p = params<MlpPolicy>({6}, "tanh");
  p.set("clip", 1.0);
  p.set("initial_std", 0.5);
  MlpPolicy policy(p, spaces(3, 2));
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  EXPECT_DOUBLE_EQ(theta(theta.size() - 1), std::log(0.5));
  Eigen::MatrixXd s(3, 2);
  s << 4.0, 0.5, -7.0, 0.2, 0.3, -0.9;
  Eigen::MatrixXd dist(4, 2);
  policy.forward(theta, s, dist);
  const Eigen::VectorXd clipped = s.col(0).cwiseMax(-1.0).cwiseMin(1.0);
  const Eigen::VectorXd ref = reference_forward(policy.network().sizes(), Activation::tanh, theta, clipped);
  EXPECT_LT((dist.col(0).head(2) - ref).norm(), 1e-12);
  EXPECT_EQ(dist(2, 1), std::log(0.5));
  EXPECT_EQ(dist(3, 0), std::log(0.5));
}

// The sampler's results must not depend on the lane (column) an episode runs in nor on the
// other episodes of the call: each column's output is bit-identical whether computed
// alone, among others, at another position or in a call of another width.
TEST(MlpPolicy, ColumnResultsAreBitIdenticalWhateverTheOtherColumns) {
  pois::Rng rng(15);
  MlpPolicy policy(params<MlpPolicy>({100, 50, 25}, "tanh"), spaces(11, 1));
  const Eigen::VectorXd theta = policy.initial_parameters(rng);
  const Eigen::MatrixXd s = random_matrix(rng, 11, 37, 2.0);
  Eigen::MatrixXd all(2, 37);
  policy.forward(theta, s, all);
  for (Eigen::Index t = 0; t < 37; ++t) {
    Eigen::MatrixXd one(2, 1);
    policy.forward(theta, s.col(t), one);
    EXPECT_TRUE(bitwise_equal(one, all.col(t))) << "column " << t;
  }
  // Reversed order, and embedded at odd offsets in wider calls with other columns.
  Eigen::MatrixXd reversed = s.rowwise().reverse(), out_reversed(2, 37);
  policy.forward(theta, reversed, out_reversed);
  EXPECT_TRUE(bitwise_equal(out_reversed.rowwise().reverse(), all));
  for (Eigen::Index width : {2, 3, 5, 16, 41}) {
    Eigen::MatrixXd block = random_matrix(rng, 11, width);
    const Eigen::Index at = width / 2;
    block.col(at) = s.col(7);
    Eigen::MatrixXd out(2, width);
    policy.forward(theta, block, out);
    EXPECT_TRUE(bitwise_equal(out.col(at), all.col(7))) << "width " << width;
  }
}

TEST(MlpController, LanesUseTheirOwnParametersIndependently) {
  pois::Rng rng(16);
  for (const char* act : {"tanh", "relu"}) {
    MlpController controller(params<MlpController>({10, 4}, act), spaces(4, 2));
    const auto p = static_cast<Eigen::Index>(controller.parameter_count());
    EXPECT_EQ(p, 10 * 4 + 10 + 4 * 10 + 4 + 2 * 4 + 2);
    Eigen::MatrixXd thetas(p, 6);
    for (Eigen::Index k = 0; k < 6; ++k) thetas.col(k) = controller.initial_parameters(rng);
    const Eigen::MatrixXd s = random_matrix(rng, 4, 6);
    Eigen::MatrixXd a(2, 6);
    controller.act(thetas, s, a);
    for (Eigen::Index k = 0; k < 6; ++k) {
      const Eigen::VectorXd ref =
          reference_forward(controller.network().sizes(), pois::gaussian_plugin::parse_activation(act),
                            thetas.col(k), s.col(k));
      EXPECT_LT((a.col(k) - ref).norm(), 1e-12) << act << " lane " << k;
      Eigen::MatrixXd alone(2, 1);
      controller.act(thetas.col(k), s.col(k), alone);
      EXPECT_TRUE(bitwise_equal(alone, a.col(k)));
    }
    // The same lane parameters through the batched forward give the same bits.
    Eigen::MatrixXd batched(2, 6);
    controller.network().forward(thetas.col(2).data(), s, batched);
    EXPECT_TRUE(bitwise_equal(batched.col(2), a.col(2)));
  }
}

TEST(Mlp, XavierInitialisationFromTheRng) {
  Mlp net(4, {100, 50, 25}, 1, Activation::tanh);
  EXPECT_EQ(net.parameter_count(), 4u * 100 + 100 + 100 * 50 + 50 + 50 * 25 + 25 + 25 + 1);
  Eigen::VectorXd a(static_cast<Eigen::Index>(net.parameter_count())), b = a, c = a;
  pois::Rng r1(5), r2(5), r3(6);
  net.initialize(r1, a.data());
  net.initialize(r2, b.data());
  net.initialize(r3, c.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const std::size_t sizes[] = {4, 100, 50, 25, 1};
  for (std::size_t l = 0; l < 4; ++l) {
    const std::size_t in = sizes[l], out = sizes[l + 1], off = net.weight_offset(l);
    const double limit = std::sqrt(6.0 / static_cast<double>(in + out));
    const auto w = a.segment(static_cast<Eigen::Index>(off), static_cast<Eigen::Index>(in * out));
    EXPECT_LE(w.cwiseAbs().maxCoeff(), limit);
    EXPECT_GT(w.cwiseAbs().maxCoeff(), 0.5 * limit);
    // Uniform on [-limit, limit]: variance limit^2 / 3.
    if (in * out >= 100) {
      EXPECT_NEAR(w.squaredNorm() / static_cast<double>(w.size()), limit * limit / 3.0,
                  0.2 * limit * limit / 3.0);
    }
    EXPECT_TRUE(
        a.segment(static_cast<Eigen::Index>(off + in * out), static_cast<Eigen::Index>(out)).isZero(0.0));
  }
}

TEST(MlpController, DeclaresNeuronLayerAndAllGroups) {
  MlpController controller(params<MlpController>({100, 50, 25}, "tanh"), spaces(4, 1));
  const auto n = controller.parameter_count();
  const auto neuron = controller.parameter_groups("neuron");
  const auto layer = controller.parameter_groups("layer");
  const auto all = controller.parameter_groups("all");
  ASSERT_EQ(neuron.size(), n);
  ASSERT_EQ(layer.size(), n);
  ASSERT_EQ(all.size(), n);
  EXPECT_TRUE(controller.parameter_groups("channel").empty());
  EXPECT_EQ(std::set<std::size_t>(all.begin(), all.end()).size(), 1u);
  EXPECT_EQ(std::set<std::size_t>(layer.begin(), layer.end()).size(), 4u);
  EXPECT_EQ(std::set<std::size_t>(neuron.begin(), neuron.end()).size(), 100u + 50 + 25 + 1);
  // A neuron's group is its incoming weights (a row of W_l) and its bias.
  std::vector<std::size_t> members(176, 0);
  for (std::size_t g : neuron) ++members[g];
  for (std::size_t g = 0; g < 176; ++g)
    EXPECT_EQ(members[g], g < 100 ? 5u : g < 150 ? 101u : g < 175 ? 51u : 26u);
  const Mlp& net = controller.network();
  const std::size_t off1 = net.weight_offset(1);     // W_1 is 50 x 100
  EXPECT_EQ(neuron[off1 + 3], 100u + 3);             // W_1(3, 0)
  EXPECT_EQ(neuron[off1 + 3 + 50 * 17], 100u + 3);   // W_1(3, 17)
  EXPECT_EQ(neuron[off1 + 50 * 100 + 3], 100u + 3);  // b_1(3)
  EXPECT_EQ(layer[off1 + 50 * 100 + 3], 1u);
}

TEST(MlpPolicy, RefusesHiddenSizesThatAreNotPositiveIntegers) {
  EXPECT_THROW(MlpPolicy(params<MlpPolicy>({10, 2.5}, "tanh"), spaces(3, 1)), std::invalid_argument);
  EXPECT_THROW(MlpController(params<MlpController>({0.0}, "tanh"), spaces(3, 1)), std::invalid_argument);
  EXPECT_NO_THROW(MlpController(params<MlpController>({3, 1}, "relu"), spaces(3, 1)));
  // The schema's lower bound refuses 0 before construction, too.
  const auto* spec = MlpPolicy::schema().find("hidden");
  ASSERT_NE(spec, nullptr);
  EXPECT_FALSE(spec->check(pois::ParamValue(std::vector<double>{100, 0})).empty());
}

}  // namespace
