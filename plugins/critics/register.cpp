// Registration of the critics (value functions).
#include <pois/plugin.hpp>

#include "linear_feature_baseline.hpp"

POIS_VALUE_FUNCTION(
    linear_feature, pois::critics_plugin::LinearFeatureBaseline,
    "rllab's LinearFeatureBaseline: ridge regression on [clip(s), clip(s)^2, u, u^2, u^3, 1], "
    "u = t / time_scale")
