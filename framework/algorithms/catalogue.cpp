// The algorithms the host implements, with their options and component slots.
#include <memory>

#include "algorithms/algorithm.hpp"
#include "algorithms/pois/a_pois.hpp"
#include "algorithms/pois/n_pois.hpp"
#include "algorithms/pois/p_pois.hpp"
#include "algorithms/pois/pois_settings.hpp"
#include "algorithms/policy_gradient/pgpe.hpp"
#include "algorithms/policy_gradient/reinforce.hpp"
#include "algorithms/trust_region/ppo.hpp"
#include "algorithms/trust_region/trpo.hpp"

namespace pois {

namespace {
std::unique_ptr<Algorithm> make_p_pois(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<PPois>(settings, components);
}
std::unique_ptr<Algorithm> make_n_pois(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<NPois>(settings, components);
}
std::unique_ptr<Algorithm> make_a_pois(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<APois>(settings, components);
}
std::unique_ptr<Algorithm> make_reinforce(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<Reinforce>(read_reinforce_settings(settings), components);
}
std::unique_ptr<Algorithm> make_pgpe(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<Pgpe>(read_pgpe_settings(settings), components);
}
std::unique_ptr<Algorithm> make_trpo(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<Trpo>(read_trpo_settings(settings), components);
}
std::unique_ptr<Algorithm> make_ppo(const Params& settings, const AlgorithmComponents& components) {
  return std::make_unique<Ppo>(read_ppo_settings(settings), components);
}

// The slots the action-based baselines share.
SlotInfo gaussian_policy_slot() {
  return {"policy",
          {Kind::action_policy},
          "",
          "",
          "stochastic differentiable policy pi_theta(a|s)",
          std::string(diagonal_gaussian)};
}
SlotInfo critic_slot(const std::string& component, bool optional, const std::string& use) {
  return {"value_function", {Kind::value_function}, "critics", component, use, "", optional};
}

std::vector<AlgorithmInfo> build_catalogue() {
  std::vector<AlgorithmInfo> all;
  {
    AlgorithmInfo p;
    p.name = "p-pois";
    p.summary = "Parameter-based POIS: a hyperpolicy over controller parameters, exact Renyi bound";
    p.behaviour = Behaviour::parameter_based;
    p.schema = pois_schema(p_pois_defaults(), false);
    p.slots = {
        {"policy", {Kind::controller}, "", "", "deterministic controller a = u_theta(s)", "", true},
        {"hyperpolicy",
         {Kind::parameter_distribution},
         "gaussian",
         "diagonal-gaussian",
         "distribution nu_rho over the controller's parameters"},
        {"divergence",
         {Kind::divergence},
         "gaussian",
         "renyi",
         "exact divergence of the hyperpolicy's family"},
        {"step",
         {Kind::step_rule, Kind::optimizer},
         "linesearch",
         "parabolic",
         "offline step rule or optimizer"},
    };
    p.create = &make_p_pois;
    all.push_back(std::move(p));
  }
  {
    AlgorithmInfo p;
    p.name = "n-pois";
    p.summary =
        "Neuron-based POIS: P-POIS with one hyperpolicy block, bound and line search per parameter group";
    p.behaviour = Behaviour::parameter_based;
    p.schema = pois_schema(n_pois_defaults(), false);
    p.schema.choice(
        "grouping", "neuron", {"neuron", "layer", "all"},
        "parameter groups learned apart: each neuron's weights and bias, each layer, or one group");
    p.slots = {
        {"policy",
         {Kind::controller},
         "",
         "",
         "deterministic controller a = u_theta(s) declaring parameter groups"},
        {"hyperpolicy",
         {Kind::parameter_distribution},
         "gaussian",
         "diagonal-gaussian",
         "distribution nu_rho over the controller's parameters, factorising over the groups"},
        {"divergence",
         {Kind::divergence},
         "gaussian",
         "renyi",
         "exact divergence of the hyperpolicy's family"},
        {"step",
         {Kind::step_rule, Kind::optimizer},
         "linesearch",
         "parabolic",
         "offline step rule or optimizer (one phase per group)"},
    };
    p.create = &make_n_pois;
    all.push_back(std::move(p));
  }
  {
    AlgorithmInfo a;
    a.name = "a-pois";
    a.summary = "Action-based POIS: a stochastic policy, per-state Renyi divergence estimate";
    a.behaviour = Behaviour::action_based;
    a.schema = pois_schema(a_pois_defaults(), true);
    a.slots = {
        gaussian_policy_slot(),
        {"divergence", {Kind::divergence}, "gaussian", "renyi", "exact divergence of the policy's family"},
        {"step",
         {Kind::step_rule, Kind::optimizer},
         "linesearch",
         "parabolic",
         "offline step rule or optimizer"},
    };
    a.create = &make_a_pois;
    all.push_back(std::move(a));
  }
  {
    AlgorithmInfo a;
    a.name = "reinforce";
    a.summary = "REINFORCE / G(PO)MDP: action-based likelihood-ratio policy gradient, one step per batch";
    a.behaviour = Behaviour::action_based;
    a.schema = reinforce_schema();
    a.slots = {
        gaussian_policy_slot(),
        {"step", {Kind::step_rule}, "linesearch", "adam", "step rule along the gradient, once per batch"},
        critic_slot("linear-feature", true, "critic V(s, t) for baseline = \"value\" (unused otherwise)"),
    };
    a.create = &make_reinforce;
    all.push_back(std::move(a));
  }
  {
    AlgorithmInfo p;
    p.name = "pgpe";
    p.summary = "PGPE: parameter-based policy gradient over a hyperpolicy, one step per batch";
    p.behaviour = Behaviour::parameter_based;
    p.schema = pgpe_schema();
    p.slots = {
        {"policy", {Kind::controller}, "", "", "deterministic controller a = u_theta(s)", "", true},
        {"hyperpolicy",
         {Kind::parameter_distribution},
         "gaussian",
         "diagonal-gaussian",
         "distribution nu_rho over the controller's parameters"},
        {"step", {Kind::step_rule}, "linesearch", "adam", "step rule along the gradient, once per batch"},
    };
    p.create = &make_pgpe;
    all.push_back(std::move(p));
  }
  {
    AlgorithmInfo a;
    a.name = "trpo";
    a.summary = "TRPO: natural gradient by conjugate gradient, KL trust region, GAE with a critic";
    a.behaviour = Behaviour::action_based;
    a.schema = trpo_schema();
    a.slots = {
        gaussian_policy_slot(),
        {"divergence",
         {Kind::divergence},
         "gaussian",
         "kl",
         "the trust region's KL (order 1) of the policy's family"},
        critic_slot("linear-feature", false, "critic V(s, t) for the advantages (GAE)"),
    };
    a.create = &make_trpo;
    all.push_back(std::move(a));
  }
  {
    AlgorithmInfo a;
    a.name = "ppo";
    a.summary = "PPO: clipped surrogate, minibatch Adam epochs, GAE with a critic";
    a.behaviour = Behaviour::action_based;
    a.schema = ppo_schema();
    a.slots = {
        gaussian_policy_slot(),
        critic_slot("mlp", false, "critic V(s, t) for the advantages (GAE), fitted each batch"),
    };
    a.create = &make_ppo;
    all.push_back(std::move(a));
  }
  return all;
}
}  // namespace

const std::vector<AlgorithmInfo>& algorithm_catalogue() {
  static const std::vector<AlgorithmInfo> catalogue = build_catalogue();
  return catalogue;
}

const AlgorithmInfo* find_algorithm(std::string_view name) {
  for (const auto& info : algorithm_catalogue())
    if (info.name == name) return &info;
  return nullptr;
}

}  // namespace pois
