#!/usr/bin/env bash
# paper_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR JOINTD_CONFIG SIMDRIVE_CONFIG BOUND_RAD
# Run through with-vcan with vcan0 up: jointd-simdrive in lock-step on vcan0, then jointd with
# JOINTD_CONFIG against it. Passes when jointd completes, its tracking metrics equal the offline
# simulator's (jointsim on the same config: delay 1, plant = model) to within BOUND_RAD, and the
# bus log (candump -L, kept as an artifact) shows NMT, SDO, SYNC, RPDO1, TPDO1, TPDO2 in order.
# With a drive as shipped (SIMDRIVE_CONFIG has `profile: as_shipped`) the bus must also show its
# as-shipped behaviours, so that the run is known to have met them.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3 jointd_config=$4 simdrive_config=$5 bound=$6
mkdir -p "$results"
bus_log=$results/candump.log

start_candump "$bus_log" vcan0 || exit 1
"$build/hal/simdrive/jointd-simdrive" --config "$simdrive_config" --interface vcan0 2>"$results/simdrive.log" &
drive_pid=$!
trap 'kill -TERM $drive_pid $candump_pid 2>/dev/null' EXIT
sleep 0.2  # the drive's socket is bound before the master resets it

"$build/src/jointd" --config "$jointd_config" --summary-json "$results/summary.json" \
  >"$results/jointd.out" 2>"$results/jointd.log"
status=$?
cat "$results/jointd.out"
if [ "$status" -ne 0 ]; then
  echo "FAILED jointd exited $status:"; cat "$results/jointd.log"; exit 1
fi
"$build/src/jointsim" --config "$jointd_config" --format json >"$results/offline.json" || exit 1
kill -TERM "$drive_pid" 2>/dev/null
wait "$drive_pid" 2>/dev/null
stop_candump

/usr/bin/python3 "$source/tests/hil/check_paper_run.py" "$results/summary.json" "$results/offline.json" \
  "$bus_log" "$bound" || exit 1

# A drive as shipped must have shown its ways on the bus, else this run proves nothing about them:
# expedited answers 0x42, a segmented upload (0x1008), its boot warning EMCY 0x8110, 0x6061 read
# as -1 while the mode switches, and jointd's heartbeat that its consumer watches.
if grep -qE '^profile: *as_shipped' "$simdrive_config"; then
  failures=0
  expect_frames() {
    local n; n=$(grep -ciE " $1" "$bus_log")
    if [ "$n" -ge "$2" ]; then echo "ok     as shipped: $3 ($n frames)"; else
      echo "FAILED as shipped: $3: $n frames of ' $1', expected >= $2"; failures=$((failures + 1)); fi
  }
  expect_frames '581#42' 1 "expedited SDO answers without size (0x42)"
  expect_frames '581#41' 1 "a segmented upload started (0x1008)"
  expect_frames '081#1081' 1 "the boot warning EMCY 0x8110"
  expect_frames '581#4.616000FF' 1 "0x6061 read as -1 while the mode switches"
  expect_frames '77F#05' 10 "jointd's heartbeat (node 127, operational)"
  exit $((failures > 0))
fi
