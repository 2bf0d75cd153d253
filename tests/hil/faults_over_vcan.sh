#!/usr/bin/env bash
# faults_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# jointd (config/hil-paper.yaml, the paper's 1 rad move) against jointd-simdrive in lock-step,
# with a fault injected mid-motion. For each row of docs/faults.md that a drive on vcan can show:
#   drive_fault   the drive faults at 1.0 s         → exit 4, reaction in the tick that saw it
#   silent        the drive stops answering at 1.0 s → exit 5 within max_bad_io_ticks (3) ticks
#   malformed     five TPDO1 with a wrong DLC        → exit 5 within 3 ticks
#   sigterm       SIGTERM mid-motion                 → exit 0, controlled stop without a jump
#   sigkill       SIGKILL mid-motion                 → the drive's own SYNC timeout stops it
# The bus (candump -L) is judged by check_fault_run.py; every run's logs are kept as artifacts.
set -uo pipefail
build=$1 source=$2 results=$3
mkdir -p "$results"
config=$source/config/hil-paper.yaml
drive_config=$source/tests/hil/data/simdrive-paper.yaml
failures=0

fail() { echo "FAILED $*"; failures=$((failures + 1)); }

# mid_motion CANDUMP_LOG: returns once 300 commands with torque have been sent (the move is under
# way; it lasts 1000 ticks). Counted on the bus, not timed: a loaded guest runs slowly.
mid_motion() {
  for _ in $(seq 6000); do
    [ "$(awk '$3 ~ /^201#0F00/ && $3 != "201#0F000000"' "$1" | wc -l)" -ge 300 ] && return
    sleep 0.01
  done
}

# start_bus DIR [--inject ARG ...]: candump and the drive, ready for jointd.
start_bus() {
  local dir=$1; shift
  mkdir -p "$dir"
  candump -L -r 8388608 vcan0 >"$dir/candump.log" &  # a large buffer: the guest's candump lags
  candump_pid=$!
  for _ in $(seq 500); do
    grep -qE '^ +vcan0 ' /proc/net/can/rcvlist_all && break
    sleep 0.01
  done
  "$build/hal/simdrive/jointd-simdrive" --config "$drive_config" --interface vcan0 "$@" 2>"$dir/simdrive.log" &
  drive_pid=$!
  sleep 0.2
}

# The guest's candump lags the bus: stop it only once its log has stopped growing.
stop_bus() {
  kill -TERM "$drive_pid" 2>/dev/null; wait "$drive_pid" 2>/dev/null
  local before=-1 now
  for _ in $(seq 50); do
    now=$(stat -c %s "$dir/candump.log")
    [ "$now" -eq "$before" ] && break
    before=$now
    sleep 0.2
  done
  kill -TERM "$candump_pid" 2>/dev/null; wait "$candump_pid" 2>/dev/null
}

# expect_exit NAME STATUS EXPECTED LOG_FRAGMENT
expect_exit() {
  if [ "$2" -eq "$3" ] && grep -qF -- "$4" "$results/$1/jointd.log"; then
    echo "ok     $1: exit $2, '$4'"
  else
    fail "$1: exit $2 (expected $3 and '$4' in the log):"; cat "$results/$1/jointd.log"
  fi
}

# The drive ends with its torque off: its last power state is one without torque.
expect_drive_stopped() {
  local last
  last=$(grep -E 'node 1: [a-z ]+ -> [a-z ]+ \(statusword' "$results/$1/simdrive.log" | tail -1)
  if echo "$last" | grep -qE -- '-> (switch on disabled|quick stop active|fault) '; then
    echo "ok     $1: the drive ended torque-free ($last)"
  else
    fail "$1: the drive's last state is not torque-free: '$last'"
  fi
}

# injected NAME EXIT LOG_FRAGMENT SCENARIO BOUND INJECTION
injected() {
  local name=$1 exit=$2 fragment=$3 scenario=$4 bound=$5 injection=$6
  local dir=$results/$name
  start_bus "$dir" --inject "$injection"
  "$build/src/jointd" --config "$config" --summary-json "$dir/summary.json" >"$dir/jointd.out" 2>"$dir/jointd.log"
  local status=$?
  stop_bus
  expect_exit "$name" "$status" "$exit" "$fragment"
  /usr/bin/python3 "$source/tests/hil/check_fault_run.py" "$scenario" "$dir/candump.log" "$bound" || fail "$name: bus check"
  expect_drive_stopped "$name"
}

injected drive_fault 4 "fault drive_fault on joint shoulder" drive_fault 1 '{kind: drive_fault, at_s: 1.0}'
injected silent 5 "fault feedback_lost on joint shoulder" silent 3 '{kind: go_silent, at_s: 1.0}'
injected malformed 5 "fault feedback_lost on joint shoulder" malformed 3 \
  '{kind: malformed_frame, at_s: 1.0, frame: tpdo1_wrong_dlc, count: 5}'

# sigterm: an asked-for stop mid-motion is a controlled stop, then disable voltage; exit 0.
dir=$results/sigterm
start_bus "$dir"
"$build/src/jointd" --config "$config" --summary-json "$dir/summary.json" >"$dir/jointd.out" 2>"$dir/jointd.log" &
jointd_pid=$!
mid_motion "$dir/candump.log"
kill -TERM "$jointd_pid"
wait "$jointd_pid"
status=$?
stop_bus
expect_exit sigterm "$status" 0 "stop requested at tick"
/usr/bin/python3 "$source/tests/hil/check_fault_run.py" controlled_stop "$dir/candump.log" 0 || fail "sigterm: bus check"
expect_drive_stopped sigterm

# sigkill: jointd dies mid-motion; nothing of it stops the drive, whose SYNC watchdog must.
dir=$results/sigkill
start_bus "$dir"
"$build/src/jointd" --config "$config" >"$dir/jointd.out" 2>"$dir/jointd.log" &
jointd_pid=$!
mid_motion "$dir/candump.log"
kill -KILL "$jointd_pid"
wait "$jointd_pid" 2>/dev/null
sleep 1.5  # > sync_timeout_s (0.5 s) of the drive, and its transitional state
stop_bus
if grep -qE 'node 1: operation enabled -> quick stop active' "$dir/simdrive.log" &&
   grep -qE 'error register 0x00 -> 0x1' "$dir/simdrive.log"; then
  echo "ok     sigkill: the drive's SYNC timeout quick-stopped it and raised its error register (EMCY 0x8100)"
else
  fail "sigkill: no SYNC-timeout quick stop in the drive's log:"; cat "$dir/simdrive.log"
fi
if grep -q ' 081#0081' "$dir/candump.log"; then
  echo "ok     sigkill: EMCY 0x8100 (communication) on the bus"
else
  fail "sigkill: no EMCY 0x8100 from node 1 on the bus"
fi
expect_drive_stopped sigkill
exit $((failures > 0))
