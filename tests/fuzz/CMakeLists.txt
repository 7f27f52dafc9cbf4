# Mutants of the shipped manifests: in process (a short run in the default suite, the
# full run labelled fuzz-long: `ctest -L fuzz` runs it, the Quick start's `-LE long`
# leaves it out) and through the pois executable with issue 16's reproducers.
set(POIS_FUZZ_PLUGINS pois-plugin-analytic pois-plugin-box2d pois-plugin-gaussian pois-plugin-linesearch
  pois-plugin-nlopt)

foreach(variant quick full)
  if(variant STREQUAL "quick")
    set(name manifest_fuzz_quick_tests)
    set(suite ManifestFuzzQuick)
    set(mutants 12)
    set(labels unit)
  else()
    set(name manifest_fuzz_tests)
    set(suite ManifestFuzz)
    set(mutants 150)
    set(labels fuzz-long)
  endif()
  pois_add_test(NAME ${name} SOURCES manifest_fuzz_test.cpp LINK pois_framework LABELS ${labels})
  target_compile_definitions(${name} PRIVATE
    POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests" POIS_FUZZ_MUTANTS=${mutants}
    POIS_FUZZ_SUITE=${suite})
  add_dependencies(${name} ${POIS_FUZZ_PLUGINS})
endforeach()

pois_add_test(NAME validate_cli_tests SOURCES validate_cli_test.cpp LINK pois::sdk)
target_compile_definitions(validate_cli_tests PRIVATE
  POIS_EXECUTABLE="$<TARGET_FILE:pois>" POIS_MANIFEST_DIR="${PROJECT_SOURCE_DIR}/apps/manifests")
add_dependencies(validate_cli_tests pois ${POIS_FUZZ_PLUGINS})
