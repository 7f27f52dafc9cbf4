// The POIS family (Metelli et al. 2018) as algorithms: pois-pois.so.
#include <pois/plugin.hpp>

#include "a_pois.hpp"
#include "n_pois.hpp"
#include "p_pois.hpp"

POIS_ALGORITHM(p_pois, pois::PPois,
               "Parameter-based POIS: a hyperpolicy over controller parameters, exact Renyi bound")
POIS_ALGORITHM(
    n_pois, pois::NPois,
    "Neuron-based POIS: P-POIS with one hyperpolicy block, bound and line search per parameter group")
POIS_ALGORITHM(a_pois, pois::APois,
               "Action-based POIS: a stochastic policy, per-state Renyi divergence estimate")
