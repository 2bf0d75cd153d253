# clang-tidy with .clang-tidy's checks (scripts/lint, label lint): over the C++ files changed
# against main (`scripts/lint build --all` lints the whole tree); and the checks are on and errors,
# shown on a planted finding.
add_test(NAME lint.clang_tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/lint ${PROJECT_BINARY_DIR})
add_test(NAME lint.check_finds_a_planted_finding
         COMMAND clang-tidy --quiet ${CMAKE_CURRENT_SOURCE_DIR}/planted.cpp -- -std=c++20)
set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint TIMEOUT 900)
set_tests_properties(lint.check_finds_a_planted_finding PROPERTIES LABELS lint TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "planted.cpp:10:[0-9]+: error: [^\n]*\\[performance-for-range-copy")
