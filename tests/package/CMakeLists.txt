# The .deb (label "package"): built with cpack from this tree, its contents, control data and
# Depends checked, installed into a throwaway root with dpkg --root, the unit verified there
# (scripts/check-package). Needs every installed target built first, as ctest runs after a build.
add_test(NAME package.deb COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-package ${PROJECT_BINARY_DIR})
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 600)

# The exported CMake package (jointd::control, jointd::can): installed into a temporary prefix, a
# small project outside the tree (tests/package/consumer) builds against it and runs. Not in
# sanitizer or fuzz trees, whose libraries need the sanitizers' runtime to link.
if(NOT JOINTD_SANITIZE AND NOT JOINTD_FUZZ)
  add_test(NAME package.consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-consumer ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER}
                   "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(package.consumer PROPERTIES LABELS package TIMEOUT 300)
endif()

# jointctl, as shipped, is the control socket's client only (docs/design.md, "Layers"): no yaml-cpp, no spdlog.
add_test(NAME package.jointctl_links_no_config_libraries COMMAND ldd $<TARGET_FILE:jointctl>)
set_tests_properties(package.jointctl_links_no_config_libraries PROPERTIES LABELS package TIMEOUT 30
                     FAIL_REGULAR_EXPRESSION "yaml|spdlog")
