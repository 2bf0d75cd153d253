# clang-tidy with .clang-tidy's checks (scripts/lint, label lint): over every .cpp of src/, hal/,
# tests/ and bench/ this tree compiles and the headers they include (the whole tree: about 15
# minutes of two cores, docs/performance.md "Lint"; scripts/test lints hal/ and the tick's layers); and
# the checks are on and errors, shown on a planted finding. clang-format (.clang-format's style,
# scripts/format --check) over the whole tree, a few seconds; and that it finds a misformatted file.
add_test(NAME lint.clang_tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/lint ${PROJECT_BINARY_DIR})
add_test(NAME lint.check_finds_a_planted_finding
         COMMAND clang-tidy --quiet ${CMAKE_CURRENT_SOURCE_DIR}/planted.cpp -- -std=c++20)
set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint TIMEOUT 3600)
set_tests_properties(lint.check_finds_a_planted_finding PROPERTIES LABELS lint TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "planted.cpp:10:[0-9]+: error: [^\n]*\\[performance-for-range-copy")
add_test(NAME lint.format COMMAND ${PROJECT_SOURCE_DIR}/scripts/format --check)
add_test(NAME lint.format_finds_a_misformatted_file
         COMMAND clang-format --dry-run -Werror --assume-filename=misformatted.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/misformatted.cpp.in)
set_tests_properties(lint.format PROPERTIES LABELS lint TIMEOUT 300)
set_tests_properties(lint.format_finds_a_misformatted_file PROPERTIES LABELS lint TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "misformatted.cpp.in:2:[0-9]+: error: code should be clang-formatted")
