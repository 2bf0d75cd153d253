#!/usr/bin/env bash
# bus_lost_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 and vcan1
# up. jointd (config/hil-two-buses.yaml: three joints on each bus) against one jointd-simdrive
# process per interface (tests/hil/data/simdrive-two-buses.yaml), and one of the two buses loses
# its drive mid-move:
#   node_silent   node 2 on vcan1 stops answering at 1.0 s (a fault plan, lock-step: tick 1000)
#   drive_killed  the drive process of vcan1 is killed (SIGKILL) mid-move: all of vcan1 is silent
# Either way all six joints must stop: every drive on both buses is sent the reaction (quick stop
# or disable) within max_bad_io_ticks (3) ticks of the first unanswered SYNC, and zero torque from
# then on (check_bus_lost.py, from candump -L of both buses); jointd exits 5 (feedback_lost, or
# heartbeat_lost when the drive's heartbeat runs out first) with a message that names the bus and
# the node; the drives that still listen end torque-free. (The
# silent or killed drive hears nothing more: stopping it is its own SYNC watchdog's job, tested
# by hil.faults_over_vcan.)
# Every run's logs are kept as artifacts.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
mkdir -p "$results"
config=$source/config/hil-two-buses.yaml
drive_config=$source/tests/hil/data/simdrive-two-buses.yaml

# start_buses DIR [vcan1's --inject ARG]: candump of both buses and a drive process on each.
start_buses() {
  dir=$1; shift
  mkdir -p "$dir"
  start_candump "$dir/candump.log" "vcan0 vcan1" -r 8388608 || fail "$dir: no bus log"
  "$build/src/jointd-simdrive" --config "$drive_config" --interface vcan0 2>"$dir/simdrive-vcan0.log" &
  vcan0_drive_pid=$!
  "$build/src/jointd-simdrive" --config "$drive_config" --interface vcan1 "$@" \
    2>"$dir/simdrive-vcan1.log" &
  vcan1_drive_pid=$!
  sleep 0.2  # the drives' sockets are bound before the master resets them
}

stop_buses() {
  sleep 1  # the drives that still listen finish their stop (quick stop active → switch on disabled)
  kill -TERM "$vcan0_drive_pid" "$vcan1_drive_pid" 2>/dev/null
  wait "$vcan0_drive_pid" "$vcan1_drive_pid" 2>/dev/null
  stop_candump
}

# judge NAME STATUS BUS NODE_REGEX "IFACE:NODE...": exit 5 and jointd's fault message names BUS
# and the node; the bus shows every drive stopped; the listed drives (those still listening) ended
# torque-free.
judge() {
  local name=$1 status=$2 bus=$3 node=$4 listening=$5
  local fault_line
  # A silent drive loses both its feedback and its heartbeat: which bound runs out first depends
  # on the guest's tick rate (3 missed SYNCs against the heartbeat's consumer time); both name it.
  fault_line=$(grep -m1 -E 'fault (feedback_lost|heartbeat_lost) ' "$dir/jointd.log")
  if [ "$status" -eq 5 ] && [[ $fault_line == *"$bus"* && $fault_line =~ node\ $node ]]; then
    echo "ok     $name: exit 5, '$fault_line'"
  else
    fail "$name: exit $status (expected 5 and a feedback_lost or heartbeat_lost line naming $bus and node $node):"
    cat "$dir/jointd.log"
  fi
  /usr/bin/python3 "$source/tests/hil/check_bus_lost.py" "$dir/candump.log" vcan1 3 || fail "$name: bus check"
  local drive last
  for drive in $listening; do
    last=$(grep -E "node ${drive#*:}: [a-z ]+ -> [a-z ]+ \(statusword" "$dir/simdrive-${drive%:*}.log" | tail -1)
    if echo "$last" | grep -qE -- '-> (switch on disabled|quick stop active|fault) '; then
      echo "ok     $name: ${drive%:*} node ${drive#*:} ended torque-free ($last)"
    else
      fail "$name: ${drive%:*} node ${drive#*:}'s last state is not torque-free: '$last'"
    fi
  done
}

start_buses "$results/node_silent" --inject '{kind: go_silent, at_s: 1.0, node_id: 2}'
"$build/src/jointd" --config "$config" --summary-json "$dir/summary.json" >"$dir/jointd.out" 2>"$dir/jointd.log"
status=$?
stop_buses
judge node_silent "$status" vcan1 2 "vcan0:1 vcan0:2 vcan0:3 vcan1:1 vcan1:3"

start_buses "$results/drive_killed"
"$build/src/jointd" --config "$config" --summary-json "$dir/summary.json" >"$dir/jointd.out" 2>"$dir/jointd.log" &
jointd_pid=$!
mid_motion "$dir/candump.log" vcan1 || fail "drive_killed: the move on vcan1 never got under way"
kill -KILL "$vcan1_drive_pid"
wait "$jointd_pid"
status=$?
stop_buses
# Which of vcan1's three nodes jointd names first is its choice: any of them.
judge drive_killed "$status" vcan1 '[123]' "vcan0:1 vcan0:2 vcan0:3"
exit $((failures > 0))
