# Hardware-in-the-loop tests over virtual CAN, labelled "hil". Each runs through with-vcan:
# directly where the kernel has vcan, else inside a user-mode-linux guest (a few seconds' boot).
# Results and artifacts (output, guest console, candump logs) land in results/<test>/.

set(hil_results ${CMAKE_CURRENT_BINARY_DIR}/results)
set(with_vcan ${CMAKE_CURRENT_SOURCE_DIR}/with-vcan)

add_executable(can_socket_smoke can_socket_smoke.cpp)
target_link_libraries(can_socket_smoke PRIVATE jointd_can jointd_warnings)

add_test(NAME hil.can_socket_smoke
  COMMAND ${with_vcan} --ifaces vcan0,vcan1 --timeout 90 ${hil_results}/can_socket_smoke --
          ${CMAKE_CURRENT_SOURCE_DIR}/can_socket_smoke.sh $<TARGET_FILE:can_socket_smoke>
          ${hil_results}/can_socket_smoke/candump.log)

add_test(NAME hil.with_vcan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/with_vcan_test.sh ${with_vcan} ${hil_results}/with_vcan)

add_test(NAME hil.simdrive_smoke
  COMMAND ${with_vcan} --timeout 90 ${hil_results}/simdrive_smoke --
          ${CMAKE_CURRENT_SOURCE_DIR}/simdrive_smoke.sh $<TARGET_FILE:jointd-simdrive>
          ${PROJECT_SOURCE_DIR}/config/simdrive.yaml ${hil_results}/simdrive_smoke)

# The runner's own --timeout ends a hung guest first and says so; ctest's is the backstop.
# RESOURCE_LOCK: where vcan is direct, the tests share the host's interfaces.
set_tests_properties(hil.can_socket_smoke hil.with_vcan hil.simdrive_smoke PROPERTIES
  LABELS hil TIMEOUT 180 RESOURCE_LOCK vcan)
