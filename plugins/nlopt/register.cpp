// Registration of the nlopt plugin's components.
#include "nlopt_optimizer.hpp"
#include "pois/plugin.hpp"

POIS_OPTIMIZER(optimizer, pois::nlopt_plugin::NloptOptimizer,
               "Offline phase by NLopt: maximise the bound, or the estimate in a d2 trust region")
