include(GoogleTest)

# Every test has a TIMEOUT, so that a test that waits for something that never comes fails
# instead of hanging the suite; the tests' own waits are bounded too (tests/unit/support/wait.hpp).
# Sanitizer trees run several times slower: scripts/test scales the timeouts there.
set(JOINTD_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplies every test's TIMEOUT (whole number; sanitizer trees run slower)")
# jointd_test_timeout(VAR SECONDS): SECONDS scaled by JOINTD_TEST_TIMEOUT_SCALE, into VAR.
function(jointd_test_timeout var seconds)
  math(EXPR scaled "${seconds} * ${JOINTD_TEST_TIMEOUT_SCALE}")
  set(${var} ${scaled} PARENT_SCOPE)
endfunction()
jointd_test_timeout(jointd_unit_timeout 60)

# All the unit test programs (`cmake --build B --target jointd_unit_tests`: what a sanitizer tree needs).
add_custom_target(jointd_unit_tests)

# jointd_unit_test(NAME SOURCES... LIBS ...): one GoogleTest program, its tests labelled "unit".
function(jointd_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main jointd_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  add_dependencies(jointd_unit_tests ${name})
  gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT ${jointd_unit_timeout}
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)
endfunction()

# jointd_fuzz_target(NAME SOURCES ... LIBS ... [CORPUS DIR]): with JOINTD_FUZZ=ON, the libFuzzer
# program fuzz_NAME (a LLVMFuzzerTestOneInput in SOURCES) and its ctest fuzz.NAME (label "fuzz",
# added by jointd_fuzz_tests() once all targets are known): its share of JOINTD_FUZZ_TOTAL_SECONDS
# of fuzzing, starting from the committed seed corpus (default tests/fuzz/corpus/NAME) and keeping
# what it finds in the build tree (tests/fuzz/work/NAME). A crash, sanitizer report, uncaught
# exception, leak, timeout (> 5 s for one input) or more than 2 GB of memory fails the test and
# leaves the input in tests/fuzz/artifacts/NAME/ of the build tree; reproduce with
# `fuzz_NAME THAT_FILE`. The target `jointd_fuzzers` builds them all.
# A fixed total, not a time per target, so that a new target does not lengthen the test command.
set(JOINTD_FUZZ_TOTAL_SECONDS 120 CACHE STRING "Seconds of fuzzing of all fuzz.* ctest tests together, split evenly")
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
  set_property(GLOBAL APPEND PROPERTY jointd_fuzz_names ${name})
  set_property(GLOBAL PROPERTY jointd_fuzz_corpus_${name} ${F_CORPUS})
endfunction()
# jointd_fuzz_tests(): the ctest test of every jointd_fuzz_target, each fuzzing
# JOINTD_FUZZ_TOTAL_SECONDS / (number of targets), at least 1 s.
function(jointd_fuzz_tests)
  get_property(names GLOBAL PROPERTY jointd_fuzz_names)
  list(LENGTH names count)
  if(count EQUAL 0)
    return()
  endif()
  math(EXPR seconds "${JOINTD_FUZZ_TOTAL_SECONDS} / ${count}")
  if(seconds LESS 1)
    set(seconds 1)
  endif()
  math(EXPR backstop "${seconds} + 120")
  foreach(name IN LISTS names)
    get_property(corpus GLOBAL PROPERTY jointd_fuzz_corpus_${name})
    set(work ${PROJECT_BINARY_DIR}/tests/fuzz/work/${name})
    set(artifacts ${PROJECT_BINARY_DIR}/tests/fuzz/artifacts/${name})
    file(MAKE_DIRECTORY ${work} ${artifacts})
    add_test(NAME fuzz.${name}
             COMMAND fuzz_${name} -max_total_time=${seconds} -timeout=5 -rss_limit_mb=2048
                     -print_final_stats=1 -artifact_prefix=${artifacts}/ ${work} ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${backstop})
  endforeach()
endfunction()

add_subdirectory(unit)
add_subdirectory(daemon)
add_subdirectory(hil)
add_subdirectory(fuzz)
add_subdirectory(package)
add_subdirectory(lint)
