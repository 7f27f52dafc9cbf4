// The [algorithm] options shared by P-POIS and A-POIS, with one schema for both.
//
//   delta                   confidence of the bound, in (0, 1); lambda = M sqrt((1-delta)/delta)
//   bound                   J | max-d2 | std-d2 | max-ess | std-ess (spec section 4)
//   estimator               is (importance sampling) | sn (self-normalised)
//   center_returns          subtract the batch mean return before estimating
//   max_offline_iterations  step-rule calls per offline phase at most
//   gradient_tolerance      stop when sqrt(g^T G^-1 g) is below this
//   improvement_tolerance   stop when a step improves the bound by less than this
//   natural_gradient        P-POIS: exact Fisher of the hyperpolicy; A-POIS: estimated
//                           Fisher sum_i wtilde_i g_i g_i^T + fisher_damping I, solved by CG
//   fisher_damping          (A-POIS) ridge added to the estimated Fisher
//   cg_iterations           (A-POIS) conjugate-gradient iterations for F^-1 g
#pragma once

#include <pois/params.hpp>
#include <string>

#include "pois/algorithm.hpp"

#include "pois/algorithms/bound.hpp"
#include "pois/algorithms/importance_sampling.hpp"
#include "pois/component.hpp"  // POIS_API
#include "pois/settings.hpp"

namespace pois {

struct PoisSettings {
  double delta = 0.4;
  BoundKind bound = BoundKind::max_d2;
  estimators::Estimator estimator = estimators::Estimator::self_normalized;
  bool center_returns = false;
  int max_offline_iterations = 100;
  double gradient_tolerance = 1e-4;
  double improvement_tolerance = 1e-4;
  bool natural_gradient = true;
  double fisher_damping = 1e-2;
  int cg_iterations = 10;
  std::string grouping = "neuron";  // (N-POIS) parameter groups learned apart
};

// Reference defaults (spec sections 5-6).
POIS_API PoisSettings p_pois_defaults();
POIS_API PoisSettings a_pois_defaults();

// Every option bound to its field, with `defaults`; the Fisher-estimate options only
// when `estimated_fisher` (A-POIS).
POIS_API SettingsSchema<PoisSettings> pois_settings_schema(const PoisSettings& defaults,
                                                           bool estimated_fisher);

// The declared parameters of pois_settings_schema() (validation, docs).
POIS_API ParamSchema pois_schema(const PoisSettings& defaults, bool estimated_fisher);

// Reads validated values; options `params` lacks keep the defaults given. Throws
// ParamError for a value whose derived quantities overflow (delta near 0).
POIS_API PoisSettings read_pois_settings(const Params& params, const PoisSettings& defaults);

// The checks every POIS method makes before its first batch: the components against
// `spec`'s slots (validate_components), delta in (0, 1), and a d2 bound only with a Renyi
// divergence of order 2. Throws SlotMismatch or std::invalid_argument naming `name`.
POIS_API void check_pois_setup(const std::string& name, const AlgorithmSpec& spec,
                               const PoisSettings& settings, const AlgorithmComponents& components);

}  // namespace pois
