// Registration of the step rules.
#include <pois/plugin.hpp>

#include "adam_step.hpp"
#include "fixed_step.hpp"
#include "parabolic_line_search.hpp"

POIS_STEP_RULE(parabolic, pois::linesearch_plugin::ParabolicLineSearch,
               "Parabolic line search along the (natural) gradient (thesis Algorithm 3)")
POIS_STEP_RULE(fixed, pois::linesearch_plugin::FixedStep, "x = x0 + step_size * direction")
POIS_STEP_RULE(adam, pois::linesearch_plugin::AdamStep,
               "Adam on the search direction within an offline phase")
