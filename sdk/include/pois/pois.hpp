// Everything a plugin author needs.
#pragma once

#include "pois/component.hpp"
#include "pois/distribution.hpp"
#include "pois/divergence.hpp"
#include "pois/environment.hpp"
#include "pois/gaussian.hpp"
#include "pois/optimization.hpp"
#include "pois/params.hpp"
#include "pois/param_error.hpp"
#include "pois/plugin.hpp"
#include "pois/policy.hpp"
#include "pois/rng.hpp"
#include "pois/space.hpp"
#include "pois/value_function.hpp"
#include "pois/version.hpp"
