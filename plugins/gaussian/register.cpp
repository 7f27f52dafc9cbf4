// Registration of the diagonal-gaussian family's components.
#include <pois/plugin.hpp>

#include "diagonal_gaussian.hpp"
#include "kl_divergence.hpp"
#include "linear_controller.hpp"
#include "linear_policy.hpp"
#include "mlp_controller.hpp"
#include "mlp_policy.hpp"
#include "renyi_divergence.hpp"

POIS_ACTION_POLICY(linear_policy, pois::gaussian_plugin::LinearPolicy,
                   "Gaussian policy, mean W clip(s) (+ b), learned state-independent log std")
POIS_CONTROLLER(linear_controller, pois::gaussian_plugin::LinearController, "a = W s + b")
POIS_ACTION_POLICY(
    mlp_policy, pois::gaussian_plugin::MlpPolicy,
    "Gaussian policy, mean MLP(clip(s)) (tanh hidden layers), learned state-independent log std")
POIS_CONTROLLER(mlp_controller, pois::gaussian_plugin::MlpController,
                "a = MLP(s), fully connected; neuron, layer or all parameter groups")
POIS_PARAMETER_DISTRIBUTION(diagonal_gaussian, pois::gaussian_plugin::DiagonalGaussian,
                            "Hyperpolicy N(mu, diag(sigma^2)), rho = [mu; log sigma]")
POIS_DIVERGENCE(renyi, pois::gaussian_plugin::RenyiDivergence,
                "Exact Renyi divergence D_alpha between diagonal Gaussians")
POIS_DIVERGENCE(kl, pois::gaussian_plugin::KlDivergence,
                "Exact KL divergence KL(P||Q) between diagonal Gaussians")
