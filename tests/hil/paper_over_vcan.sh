#!/usr/bin/env bash
# paper_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR JOINTD_CONFIG SIMDRIVE_CONFIG BOUND_RAD [IFACE[=SIMDRIVE_CONFIG]...]
# Run through with-vcan with the interfaces up (default: vcan0 alone): one jointd-simdrive process
# in lock-step on each IFACE (with SIMDRIVE_CONFIG, or the one given after its `=`), then jointd
# with JOINTD_CONFIG against them. Passes when jointd completes, its tracking metrics equal the
# offline simulator's (jointsim on the same config: delay 1, plant = model) for every joint to
# within BOUND_RAD, and each bus's log (candump -L of all of them, kept as an artifact) shows NMT,
# SDO, SYNC, RPDO1, TPDO1, TPDO2 in order; check_sync_gaps.py prints the largest gap between two
# SYNCs, and asserts it <= 2 periods + HIL_SYNC_GAP_ALLOWANCE_S when that is set (unset: reported
# only, for the guest's stalls of up to seconds under load). With CHECK_CLEAN_STOP set, no EMCY but error resets after the stop (check_clean_stop.py);
# with LOSSY set, ticks with a missed answer are allowed up to the misses jointd counted; with
# NO_DUPLICATES set, jointd may count a duplicate TPDO only beside a miss or a late answer (the
# drive sends none twice; check_paper_run.py --no-duplicates). With a
# drive as shipped (its config has
# `profile: as_shipped`) its bus must also show its as-shipped behaviours, so that the run is known
# to have met them. With ONE_DRIVE_PROCESS set, one jointd-simdrive serves every IFACE with
# SIMDRIVE_CONFIG (its nodes name their interfaces: one coupled arm behind all of them). With
# ARM_RELEASED set to such a config, arm_released.sh follows: that arm, never enabled, must fall as
# its in-process integration says.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3 jointd_config=$4 simdrive_config=$5 bound=$6
shift 6
(($#)) || set -- vcan0
mkdir -p "$results"
bus_log=$results/candump.log

declare -A drive_config_of
ifaces=()
for spec in "$@"; do
  iface=${spec%%=*}
  ifaces+=("$iface")
  drive_config_of[$iface]=$simdrive_config
  [[ $spec == *=* ]] && drive_config_of[$iface]=${spec#*=}
done

start_candump "$bus_log" "${ifaces[*]}" || exit 1
drive_pids=()
trap 'kill -TERM "${drive_pids[@]}" $candump_pid 2>/dev/null' EXIT
if [ -n "${ONE_DRIVE_PROCESS:-}" ]; then
  "$build/src/jointd-simdrive" --config "$simdrive_config" 2>"$results/simdrive.log" &
  drive_pids+=($!)
else
  for iface in "${ifaces[@]}"; do
    "$build/src/jointd-simdrive" --config "${drive_config_of[$iface]}" --interface "$iface" \
      2>"$results/simdrive-$iface.log" &
    drive_pids+=($!)
  done
fi
sleep 0.2  # the drives' sockets are bound before the master resets them

"$build/src/jointd" --config "$jointd_config" --summary-json "$results/summary.json" \
  >"$results/jointd.out" 2>"$results/jointd.log"
status=$?
cat "$results/jointd.out"
if [ "$status" -ne 0 ]; then
  echo "FAILED jointd exited $status:"; cat "$results/jointd.log"; exit 1
fi
# ARM_RELEASED: where the arm is after the stop (disabled, pre-operational): check_arm_stopped.py.
[ -n "${ARM_RELEASED:-}" ] && { sleep 0.3; read_positions "$simdrive_config"; }
started=$SECONDS
"$build/src/jointsim" --config "$jointd_config" --format json >"$results/offline.json" || exit 1
# CHECK_CLEAN_STOP: the drives stay up a second past jointd's exit, for a 0x1016 left armed to show.
[ -n "${CHECK_CLEAN_STOP:-}" ] && ((SECONDS - started < 2)) && sleep 1
kill -TERM "${drive_pids[@]}" 2>/dev/null
wait "${drive_pids[@]}" 2>/dev/null
stop_candump

# LOSSY: the drive skips answers on purpose; ticks with a missed answer are expected, and counted.
/usr/bin/python3 "$source/tests/hil/check_paper_run.py" "$results/summary.json" "$results/offline.json" \
  "$bus_log" "$bound" ${LOSSY:+--lossy} ${NO_DUPLICATES:+--no-duplicates} || exit 1
# Every paper run: the largest SYNC gap on each bus, within 2 periods + the guest's allowance.
period=$(awk '$1 == "control_period_s:" { print $2 }' "$jointd_config")
/usr/bin/python3 "$source/tests/hil/check_sync_gaps.py" "$bus_log" "$period" \
  "${HIL_SYNC_GAP_ALLOWANCE_S:-report}" "${ifaces[@]}" || exit 1
if [ -n "${CHECK_CLEAN_STOP:-}" ]; then
  /usr/bin/python3 "$source/tests/hil/check_clean_stop.py" "$bus_log" "${ifaces[@]}" || exit 1
fi

# ARM_RELEASED: the arm without SYNC or torque, on the drive's own clock: after the stop it fell
# from where it was held (check_arm_stopped.py), and released at power-on it falls as its
# in-process integration says (arm_released.sh).
if [ -n "${ARM_RELEASED:-}" ]; then
  /usr/bin/python3 "$source/tests/hil/check_arm_stopped.py" "$bus_log" || exit 1
  "$source/tests/hil/arm_released.sh" "$build" "$source" "$results" "$ARM_RELEASED" "${ifaces[@]}" || exit 1
fi

# A drive as shipped must have shown its ways on its bus, else this run proves nothing about them:
# expedited answers 0x42, a segmented upload (0x1008), its boot warning EMCY 0x8110, 0x6061 read
# as -1 while the mode switches, and jointd's heartbeat that its consumer watches (node 1's frames).
failures=0
expect_frames() {  # expect_frames IFACE FRAME_REGEX COUNT WHAT
  local n; n=$(grep -ciE " $1 $2" "$bus_log")
  if [ "$n" -ge "$3" ]; then echo "ok     as shipped on $1: $4 ($n frames)"; else
    echo "FAILED as shipped on $1: $4: $n frames of '$1 $2', expected >= $3"; failures=$((failures + 1)); fi
}
for iface in "${ifaces[@]}"; do
  grep -qE '^profile: *as_shipped' "${drive_config_of[$iface]}" || continue
  expect_frames "$iface" '581#42' 1 "expedited SDO answers without size (0x42)"
  expect_frames "$iface" '581#41' 1 "a segmented upload started (0x1008)"
  expect_frames "$iface" '081#1081' 1 "the boot warning EMCY 0x8110"
  expect_frames "$iface" '581#4.616000FF' 1 "0x6061 read as -1 while the mode switches"
  expect_frames "$iface" '77F#05' 10 "jointd's heartbeat (node 127, operational)"
done
exit $((failures > 0))
