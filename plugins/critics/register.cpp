// Registration of the critics (value functions).
#include <pois/plugin.hpp>

#include "linear_feature_baseline.hpp"
#include "mlp_value_function.hpp"

POIS_VALUE_FUNCTION(
    linear_feature, pois::critics_plugin::LinearFeatureBaseline,
    "rllab's LinearFeatureBaseline: ridge regression on [clip(s), clip(s)^2, u, u^2, u^3, 1], "
    "u = t / time_scale")
POIS_VALUE_FUNCTION(
    mlp, pois::critics_plugin::MlpValueFunction,
    "V = MLP(standardised s), tanh hidden layers, linear output, Adam on shuffled minibatches")
