# The .deb (label "package"): built with cpack from this tree, its contents, control data and
# Depends checked, installed into a throwaway root with dpkg --root, the unit verified there
# (scripts/check-package). Needs every installed target built first, as ctest runs after a build.
add_test(NAME package.deb COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-package ${PROJECT_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 600)
