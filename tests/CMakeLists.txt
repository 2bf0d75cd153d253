include(GoogleTest)

# jointd_unit_test(NAME SOURCES... LIBS ...): one GoogleTest program, its tests labelled "unit".
function(jointd_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main jointd_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  gtest_discover_tests(${name} PROPERTIES LABELS unit
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)
endfunction()

# jointd_fuzz_target(NAME SOURCES ... LIBS ... [CORPUS DIR]): with JOINTD_FUZZ=ON, the libFuzzer
# program fuzz_NAME (a LLVMFuzzerTestOneInput in SOURCES) and its ctest fuzz.NAME (label "fuzz"):
# JOINTD_FUZZ_SECONDS of fuzzing that starts from the committed seed corpus (default
# tests/fuzz/corpus/NAME) and keeps what it finds in the build tree (tests/fuzz/work/NAME). A crash,
# sanitizer report, uncaught exception, leak, timeout (> 5 s for one input) or more than 2 GB of
# memory fails the test and leaves the input in tests/fuzz/artifacts/NAME/ of the build tree;
# reproduce with `fuzz_NAME THAT_FILE`. The target `jointd_fuzzers` builds them all.
set(JOINTD_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz.* ctest test fuzzes")
if(JOINTD_FUZZ)
  add_custom_target(jointd_fuzzers)
endif()
function(jointd_fuzz_target name)
  if(NOT JOINTD_FUZZ)
    return()
  endif()
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS" ${ARGN})
  if(NOT F_CORPUS)
    set(F_CORPUS ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
  endif()
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} jointd_warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(jointd_fuzzers fuzz_${name})
  set(work ${PROJECT_BINARY_DIR}/tests/fuzz/work/${name})
  set(artifacts ${PROJECT_BINARY_DIR}/tests/fuzz/artifacts/${name})
  file(MAKE_DIRECTORY ${work} ${artifacts})
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name} -max_total_time=${JOINTD_FUZZ_SECONDS} -timeout=5 -rss_limit_mb=2048
                   -print_final_stats=1 -artifact_prefix=${artifacts}/ ${work} ${F_CORPUS})
  math(EXPR backstop "${JOINTD_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${backstop})
endfunction()

add_subdirectory(unit)
add_subdirectory(daemon)
add_subdirectory(hil)
add_subdirectory(fuzz)
