#!/usr/bin/env bash
# startup_failures.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# jointd (config/hil-paper.yaml) against a bus where start-up cannot succeed:
#   no drive at all                 → boot-up timeout
#   the drive aborts the 0x6076 read → SDO abort with its code and text
#   the drive is stuck in fault     → enabling fails, naming the state
# Each must end with exit code 1 (start-up failure) and a message that says so, and no RPDO1
# with a non-zero torque may ever appear on the bus (candump -L logs kept as artifacts).
set -uo pipefail
build=$1 source=$2 results=$3
mkdir -p "$results"
config=$source/config/hil-paper.yaml
drive_config=$source/tests/hil/data/simdrive-paper.yaml
failures=0

# scenario NAME EXPECTED_MESSAGE [simdrive --inject arguments ...]; "none" as the first injection
# means no drive runs at all.
scenario() {
  local name=$1 expected=$2; shift 2
  local dir=$results/$name
  mkdir -p "$dir"
  candump -L vcan0 >"$dir/candump.log" &
  local candump_pid=$! drive_pid=
  for _ in $(seq 500); do
    grep -qE '^ +vcan0 ' /proc/net/can/rcvlist_all && break
    sleep 0.01
  done
  if [ "${1:-}" != none ]; then
    local injections=()
    for i in "$@"; do injections+=(--inject "$i"); done
    "$build/hal/simdrive/jointd-simdrive" --config "$drive_config" --interface vcan0 "${injections[@]}" \
      2>"$dir/simdrive.log" &
    drive_pid=$!
    sleep 0.2
  fi
  "$build/src/jointd" --config "$config" >"$dir/jointd.out" 2>"$dir/jointd.log"
  local status=$?
  [ -n "$drive_pid" ] && kill -TERM "$drive_pid" && wait "$drive_pid" 2>/dev/null
  sleep 0.1
  kill -TERM "$candump_pid"; wait "$candump_pid" 2>/dev/null
  if [ "$status" -eq 1 ] && grep -qF -- "$expected" "$dir/jointd.log"; then
    echo "ok     $name: exit 1, '$expected'"
  else
    echo "FAILED $name: exit $status, expected 1 and '$expected' in:"; cat "$dir/jointd.log"
    failures=$((failures + 1))
  fi
  # RPDO1 of node 1: 201#CCCCTTTT, torque TTTT little-endian.
  if awk '{print $3}' "$dir/candump.log" | grep -E '^201#' | grep -vqE '^201#....0000$'; then
    echo "FAILED $name: a non-zero torque was sent:"; grep -E ' 201#' "$dir/candump.log" | grep -vE '#....0000$' | head
    failures=$((failures + 1))
  else
    echo "ok     $name: no torque sent ($(grep -c ' 201#' "$dir/candump.log") RPDO1 frames, all zero torque)"
  fi
}

scenario no_drive "no boot-up from node(s) 1 on vcan0" none
scenario sdo_abort "object 0x6076:00: SDO read aborted by the drive: general error (0x08000000)" \
  '{kind: sdo_abort, index: 0x6076, sub_index: 0, abort_code: 0x08000000}'
scenario stuck_in_fault "node 1 did not reach 'operation enabled': stuck in 'fault'" \
  '{kind: drive_fault, at_s: 0}' '{kind: refuse_fault_reset}'
exit $((failures > 0))
