// Conformance checks of one algorithm of a plugin library: what `pois check-plugin` runs
// for each algorithm. The checks build experiments around it (run/experiment.hpp) and
// feed its update() batches the host's sampler collected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "conformance/check_options.hpp"
#include "conformance/check_result.hpp"
#include "manifest/resolve.hpp"
#include "pois/params.hpp"
#include "registry/plugin_library.hpp"

namespace pois::conformance {

// The experiment the checks make instances of: `manifest` with its [algorithm] name and
// plugin set to `algorithm` of `library`, or, with an empty path, a small one (10
// episodes of 25 steps of analytic/lqg, 1 thread, seed `seed`) whose slots take the
// algorithm's default components, or by kind gaussian/linear-policy (action policy) and
// gaussian/linear-controller (controller); `fallback` 1 takes the MLP ones instead. Plugins
// are searched in the library's directory first. Throws InputError naming the manifest (or
// the slot no default fills).
ResolvedManifest algorithm_experiment(const PluginLibrary& library, const AlgorithmInfo& algorithm,
                                      const std::filesystem::path& manifest, std::uint64_t seed,
                                      std::size_t fallback = 0);

// `given` holds values for some of the algorithm's settings (validated against its
// schema by the caller); the others are the manifest's, or their defaults.
CheckResults check_algorithm(const PluginLibrary& library, const AlgorithmInfo& algorithm,
                             const Params& given, const CheckOptions& options);

}  // namespace pois::conformance
