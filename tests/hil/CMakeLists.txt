# Hardware-in-the-loop tests over virtual CAN, labelled "hil". Each runs through with-vcan:
# directly where the kernel has vcan, else inside a user-mode-linux guest (a few seconds' boot;
# scripts/test runs them all under one with-vcan, so that they share one boot).
# Results and artifacts (output, guest console, candump logs) land in results/<test>/.

set(hil_results ${CMAKE_CURRENT_BINARY_DIR}/results)
set(with_vcan ${CMAKE_CURRENT_SOURCE_DIR}/with-vcan)

add_executable(can_socket_smoke can_socket_smoke.cpp)
target_link_libraries(can_socket_smoke PRIVATE jointd_can jointd_warnings)
add_executable(arm_fall arm_fall.cpp)
target_link_libraries(arm_fall PRIVATE jointd_arm_model jointd_model jointd_warnings)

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

# jointd's CiA 402 master against jointd-simdrive in lock-step over vcan0: the tracking metrics
# must equal the offline simulator's (delay 1) to within the CAN units' quantisation: a command
# rounds to 1 ‰ of the 10 N·m rated torque (±0.005 N·m), which the PD holds against with at most
# 0.005/k_p rad, plus one position increment (6e-6 rad): 2.6e-4 rad for the paper's k_p = 10,
# 6.3e-4 rad for the 3-joint run's smallest k_p = 8. See docs/hil.md. as-shipped: the same
# config/hil-paper.yaml against the drive as it comes out of its box (tests/hil/data/
# simdrive-as-shipped.yaml): jointd's commissioning must make it track as the friendly one does.
# The friendly drive sends no TPDO twice: the paper run counts a duplicate only beside a miss or a
# late answer, where time cannot tell (NO_DUPLICATES, check_paper_run.py --no-duplicates).
foreach(run IN ITEMS paper as-shipped 3-joints)
  if(run STREQUAL paper OR run STREQUAL as-shipped)
    set(jointd_config ${PROJECT_SOURCE_DIR}/config/hil-paper.yaml)
    set(bound 2.6e-4)
  else()
    set(jointd_config ${CMAKE_CURRENT_SOURCE_DIR}/data/hil-${run}.yaml)
    set(bound 6.3e-4)
  endif()
  set(checks)
  if(run STREQUAL paper)
    set(checks env NO_DUPLICATES=1)
  endif()
  add_test(NAME hil.${run}_over_vcan
    COMMAND ${with_vcan} --timeout 240 ${hil_results}/${run}_over_vcan -- ${checks}
            ${CMAKE_CURRENT_SOURCE_DIR}/paper_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${hil_results}/${run}_over_vcan/out ${jointd_config}
            ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-${run}.yaml ${bound})
  set_tests_properties(hil.${run}_over_vcan PROPERTIES LABELS hil TIMEOUT 300 RESOURCE_LOCK vcan)
endforeach()

# jointd --commission config/hil-paper.yaml against the friendly and the as-shipped drive: exit 0
# with the report, and from the drive's side nothing enabled, no torque but 0 (docs/drives.md,
# "The commissioning run").
foreach(drive IN ITEMS paper as-shipped)
  add_test(NAME hil.commission_${drive}_over_vcan
    COMMAND ${with_vcan} --timeout 120 ${hil_results}/commission_${drive}_over_vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/commission_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${hil_results}/commission_${drive}_over_vcan/out ${PROJECT_SOURCE_DIR}/config/hil-paper.yaml
            ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-${drive}.yaml)
  set_tests_properties(hil.commission_${drive}_over_vcan PROPERTIES LABELS hil TIMEOUT 180 RESOURCE_LOCK vcan)
endforeach()

# The drives' fields in status over vcan: a warning EMCY and a late answer injected in the drive,
# read back by `jointctl drives --json` while jointd runs, against the bus (docs/drives.md,
# "Seeing the drives").
add_test(NAME hil.drives_status_over_vcan
  COMMAND ${with_vcan} --timeout 150 ${hil_results}/drives_status_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/drives_status_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/drives_status_over_vcan/out)
set_tests_properties(hil.drives_status_over_vcan PROPERTIES LABELS hil TIMEOUT 200 RESOURCE_LOCK vcan)

# A new user's walk through docs/drives.md's step by step: the drive's EDS, the config,
# --check-config, --commission (nothing enabled, torque 0 on the bus), service mode with
# `jointctl drives`, a move to 0.2 rad (jointctl and the drive's TPDO1 agree): the friendly drive at
# 50 ms and the drive as shipped at 50 ms (its EDS asks for drive.rated_torque_mnm). About 60-80 s each
# (at 10 ms the loaded guest missed half the answers, docs/drives.md).
foreach(walk IN ITEMS friendly:0.05 as-shipped:0.05)
  string(REPLACE ":" ";" walk ${walk})
  list(GET walk 0 profile)
  list(GET walk 1 period)
  set(name drives_walk_${profile}_over_vcan)
  add_test(NAME hil.${name}
    COMMAND ${with_vcan} --timeout 150 ${hil_results}/${name} --
            ${CMAKE_CURRENT_SOURCE_DIR}/drives_walk_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${hil_results}/${name}/out ${profile} ${period})
  set_tests_properties(hil.${name} PROPERTIES LABELS hil TIMEOUT 200 RESOURCE_LOCK vcan)
endforeach()

# Six joints on two buses (config/hil-two-buses.yaml: nodes 1-3 on vcan0 and on vcan1), one
# jointd-simdrive process per interface: every joint within the paper run's bound of jointsim.
add_test(NAME hil.two_buses_over_vcan
  COMMAND ${with_vcan} --ifaces vcan0,vcan1 --timeout 360 ${hil_results}/two_buses_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/paper_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/two_buses_over_vcan/out ${PROJECT_SOURCE_DIR}/config/hil-two-buses.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-two-buses.yaml 2.6e-4 vcan0 vcan1)
set_tests_properties(hil.two_buses_over_vcan PROPERTIES LABELS hil TIMEOUT 420 RESOURCE_LOCK vcan)
# The same with vcan1's drives as shipped (tests/hil/data/simdrive-two-buses-as-shipped.yaml):
# one config commissions both kinds of drive in one run, and both track alike.
add_test(NAME hil.two_buses_as-shipped_over_vcan
  COMMAND ${with_vcan} --ifaces vcan0,vcan1 --timeout 360 ${hil_results}/two_buses_as-shipped_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/paper_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/two_buses_as-shipped_over_vcan/out ${PROJECT_SOURCE_DIR}/config/hil-two-buses.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-two-buses.yaml 2.6e-4
          vcan0 vcan1=${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-two-buses-as-shipped.yaml)
set_tests_properties(hil.two_buses_as-shipped_over_vcan PROPERTIES LABELS hil TIMEOUT 420 RESOURCE_LOCK vcan)

# The six-joint arm (config/hil-arm.yaml, config/arm.urdf) over vcan0 and vcan1 against one
# jointd-simdrive serving all six nodes with one coupled plant (tests/hil/data/simdrive-arm.yaml):
# every joint within its CAN bound of jointsim on the same config (derived joint by joint in
# docs/hil.md, "The arm's bound"); then the same arm released where the moves end, never enabled,
# must fall as its in-process integration says (arm_released.sh).
add_test(NAME hil.arm_over_vcan
  COMMAND ${CMAKE_COMMAND} -E env ONE_DRIVE_PROCESS=1
          ARM_RELEASED=${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-arm-released.yaml
          ${with_vcan} --ifaces vcan0,vcan1 --timeout 600 ${hil_results}/arm_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/paper_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/arm_over_vcan/out ${PROJECT_SOURCE_DIR}/config/hil-arm.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-arm.yaml
          2.924e-4,7.643e-5,1.475e-4,1.302e-3,2.447e-4,3.400e-4 vcan0 vcan1)
# The bounds: each joint's quantisation bound b_j of docs/hil.md ("The arm's bound"), in the
# config's joint order (shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3).
# 600 s: at load average 11 the guest ran 2101 ticks at 5-7 a second (2026-12-24), and the released
# arm adds a drive's boot and its SDO readings (up to 80 s, one cansend a second in that guest).
set_tests_properties(hil.arm_over_vcan PROPERTIES LABELS hil TIMEOUT 660 RESOURCE_LOCK vcan)

# One of two buses loses its drive mid-move (a node falls silent; the bus's drive process is
# killed): all six joints stop on both buses, and jointd's message names the bus and the node.
add_test(NAME hil.bus_lost_over_vcan
  COMMAND ${with_vcan} --ifaces vcan0,vcan1 --timeout 420 ${hil_results}/bus_lost_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/bus_lost_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/bus_lost_over_vcan/out)
set_tests_properties(hil.bus_lost_over_vcan PROPERTIES LABELS hil TIMEOUT 480 RESOURCE_LOCK vcan)

# Start-up that cannot succeed (no drive, an SDO abort, a drive stuck in fault, and each refusal of
# the drive's configuration: not CiA 402, a mapping entry aborted, 0x6076 = 0, the mode never
# reached; an unknown velocity unit as a config error): exit code 1 (2), a message naming the
# cause, and never a non-zero torque on the bus.
add_test(NAME hil.startup_failures
  COMMAND ${with_vcan} --timeout 240 ${hil_results}/startup_failures --
          ${CMAKE_CURRENT_SOURCE_DIR}/startup_failures.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/startup_failures/out)
set_tests_properties(hil.startup_failures PROPERTIES LABELS hil TIMEOUT 300 RESOURCE_LOCK vcan)

# Faults mid-motion (docs/faults.md): a drive fault, a silent drive, malformed TPDOs, SIGTERM and
# SIGKILL of jointd: the detection latency counted in SYNCs on the bus within its bound, the
# reaction on the bus, zero torque after it, and the drive torque-free at the end. SIGKILL also
# against the drive as shipped (no SYNC watchdog): stopped by its consumer of jointd's heartbeat
# within the consumer time (last 0x77F → EMCY 0x8130), and, without the heartbeat, not at all.
add_test(NAME hil.faults_over_vcan
  COMMAND ${with_vcan} --timeout 420 ${hil_results}/faults_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/faults_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/faults_over_vcan/out)
set_tests_properties(hil.faults_over_vcan PROPERTIES LABELS hil TIMEOUT 480 RESOURCE_LOCK vcan)

# The paper's run while cangen floods vcan0 with bad frames (random COB-IDs with lengths no
# object has, node 1's COB-IDs with wrong lengths): completes within the paper run's bound, or
# stops with a clear fault; never a crash; the drive ends without torque. See docs/faults.md.
add_test(NAME hil.flood_over_vcan
  COMMAND ${with_vcan} --timeout 240 ${hil_results}/flood_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/flood_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/flood_over_vcan/out ${PROJECT_SOURCE_DIR}/config/hil-paper.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/data/simdrive-paper.yaml 2.6e-4)
set_tests_properties(hil.flood_over_vcan PROPERTIES LABELS hil TIMEOUT 300 RESOURCE_LOCK vcan)

# Service mode over vcan: jointctl moves the joint through jointd's control socket, the CiA 402
# master and jointd-simdrive; the joint reaches the target and SIGTERM stops it cleanly.
add_test(NAME hil.service_over_vcan
  COMMAND ${with_vcan} --timeout 240 ${hil_results}/service_over_vcan --
          ${CMAKE_CURRENT_SOURCE_DIR}/service_over_vcan.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${hil_results}/service_over_vcan/out)
set_tests_properties(hil.service_over_vcan PROPERTIES LABELS hil TIMEOUT 300 RESOURCE_LOCK vcan)

# A real bus's imperfections in the drive (tests/hil/imperfect_drives_over_vcan.sh has the list,
# docs/hil.md the keys): the paper's move with a 1 s dwell completes within the paper run's bound
# against a lossy, a padded, an event-only (compact mapping), a strictly SYNC-watching and a late
# drive, and leaves no EMCY after the stop; a reboot mid-move stops it with drive_rebooted (exit
# 4), five unanswered SYNCs with feedback_lost (exit 5) within 3 ticks. Each reports its largest
# SYNC gap. One guest boot each here; scripts/test runs them all in one.
foreach(scenario IN ITEMS lossy padded event-only strict-watchdog late reboot misses)
  add_test(NAME hil.${scenario}_over_vcan
    COMMAND ${with_vcan} --timeout 150 ${hil_results}/${scenario}_over_vcan --
            ${CMAKE_CURRENT_SOURCE_DIR}/imperfect_drives_over_vcan.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${hil_results}/${scenario}_over_vcan/out ${scenario})
  set_tests_properties(hil.${scenario}_over_vcan PROPERTIES LABELS hil TIMEOUT 200 RESOURCE_LOCK vcan)
endforeach()
