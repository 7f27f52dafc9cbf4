// The algorithms the host implements, with their options and component slots.
#include <memory>

#include "algorithms/a_pois.hpp"
#include "algorithms/algorithm.hpp"
#include "algorithms/n_pois.hpp"
#include "algorithms/p_pois.hpp"
#include "algorithms/pois_settings.hpp"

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

std::vector<AlgorithmInfo> build_catalogue() {
  std::vector<AlgorithmInfo> all;
  {
    AlgorithmInfo p;
    p.name = "p-pois";
    p.summary = "Parameter-based POIS: a hyperpolicy over controller parameters, exact Renyi bound";
    p.behaviour = Behaviour::parameter_based;
    p.schema = pois_schema(p_pois_defaults(), false);
    p.slots = {
        {"policy", {Kind::controller}, "", "", "deterministic controller a = u_theta(s)"},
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
        {"policy", {Kind::action_policy}, "", "", "stochastic differentiable policy pi_theta(a|s)"},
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
