# Every C++ file of the tree follows the one .clang-format, as Debian 12's clang-format 14
# applies it (other versions break some lines differently, so only 14 is asked).
find_program(POIS_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(POIS_CLANG_FORMAT)
  execute_process(COMMAND ${POIS_CLANG_FORMAT} --version OUTPUT_VARIABLE clang_format_version)
endif()
if(POIS_CLANG_FORMAT AND clang_format_version MATCHES "version 14\\.")
  add_test(NAME format.clang_format
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${POIS_CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
  set_tests_properties(format.clang_format PROPERTIES LABELS format)
else()
  message(STATUS "clang-format 14 not found: the format test is not built (apt-get install clang-format-14)")
endif()
