// Conformance checks of one plugin component: what `pois check-plugin` runs for each
// component of a library. The checks that apply depend on the component's kind.
#pragma once

#include "conformance/check_options.hpp"
#include "conformance/check_result.hpp"
#include "pois/params.hpp"
#include "registry/plugin_library.hpp"

namespace pois::conformance {

// `given` holds values for some of the component's parameters (validated against its
// schema by the caller); every other parameter takes its default.
CheckResults check_component(const PluginLibrary& library, const ComponentInfo& component,
                             const Params& given, const CheckOptions& options);

}  // namespace pois::conformance
