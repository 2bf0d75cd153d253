#!/usr/bin/env bash
# faults_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# jointd (config/hil-paper.yaml, the paper's 1 rad move) against jointd-simdrive in lock-step,
# with a fault injected mid-motion. For each row of docs/faults.md that a drive on vcan can show:
#   drive_fault   the drive faults at 1.0 s         → exit 4, reaction in the tick that saw it
#   silent        the drive stops answering at 1.0 s → exit 5 within max_bad_io_ticks (3) ticks
#   malformed     five TPDO1 with a wrong DLC        → exit 5 within 3 ticks
#   sigterm       SIGTERM mid-motion                 → exit 0, controlled stop without a jump
#   sigkill       SIGKILL mid-motion                 → the drive's own SYNC timeout stops it
#   sigkill_as_shipped   likewise, a drive without SYNC watchdog → jointd's heartbeat stops, the
#                 drive's consumer (0x1016, 300 ms) quick-stops it (0x6007), EMCY 0x8130
#   sigkill_no_heartbeat the contrast: master_heartbeat_ms: 0 → the drive keeps its torque
# The bus (candump -L) is judged by check_fault_run.py; every run's logs are kept as artifacts.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
mkdir -p "$results"
config=$source/config/hil-paper.yaml
drive_config=$source/tests/hil/data/simdrive-paper.yaml

# start_bus DIR [--inject ARG ...]: candump and the drive, ready for jointd.
start_bus() {
  local dir=$1; shift
  mkdir -p "$dir"
  # A large receive buffer: the guest's candump lags the bus.
  start_candump "$dir/candump.log" vcan0 -r 8388608 || fail "$dir: no bus log"
  "$build/src/jointd-simdrive" --config "$drive_config" --interface vcan0 "$@" 2>"$dir/simdrive.log" &
  drive_pid=$!
  sleep 0.2
}

stop_bus() {
  kill -TERM "$drive_pid" 2>/dev/null; wait "$drive_pid" 2>/dev/null
  stop_candump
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

# jointd's config with its heartbeat off (can.master_heartbeat_ms: 0, so no 0x1016 either): for
# the drive's own SYNC watchdog alone (sigkill), and for the contrast (sigkill_no_heartbeat).
no_heartbeat_config=$results/hil-paper-no-heartbeat.yaml
sed 's/^can:$/can:\n  master_heartbeat_ms: 0/' "$config" >"$no_heartbeat_config"

# sigkill: jointd dies mid-motion; nothing of it stops the drive, whose SYNC watchdog must (jointd's
# heartbeat off: with it, the drive's 300 ms consumer time would stop it before its 0.5 s SYNC
# timeout, see sigkill_as_shipped).
dir=$results/sigkill
start_bus "$dir"
"$build/src/jointd" --config "$no_heartbeat_config" >"$dir/jointd.out" 2>"$dir/jointd.log" &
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

# sigkill_as_shipped: the same against a drive as shipped (tests/hil/data/simdrive-as-shipped.yaml):
# no SYNC watchdog of its own; only jointd's heartbeat (0x77F every 100 ms, can.master_heartbeat_ms)
# watched through the 0x1016:01 entry jointd wrote (consumer time 300 ms) with 0x6007 = quick stop
# may stop it. Measured from the bus: last heartbeat → EMCY 0x8130 (docs/faults.md).
dir=$results/sigkill_as_shipped
drive_config=$source/tests/hil/data/simdrive-as-shipped.yaml start_bus "$dir"
"$build/src/jointd" --config "$config" >"$dir/jointd.out" 2>"$dir/jointd.log" &
jointd_pid=$!
mid_motion "$dir/candump.log"
kill -KILL "$jointd_pid"
wait "$jointd_pid" 2>/dev/null
sleep 1.5  # > the consumer time (0.3 s), and the quick stop's end without SYNC (sync_timeout_s 0.5 s)
stop_bus
/usr/bin/python3 "$source/tests/hil/check_heartbeat_stop.py" "$dir/candump.log" "$dir/simdrive.log" 300 200 ||
  fail "sigkill_as_shipped: heartbeat-loss stop"
expect_drive_stopped sigkill_as_shipped

# sigkill_no_heartbeat: the contrast, the drive as shipped with jointd's heartbeat off
# (can.master_heartbeat_ms: 0, so no 0x1016 either): after SIGKILL nothing stops it, and it keeps
# the last torque. This is why the heartbeat is on by default.
dir=$results/sigkill_no_heartbeat
drive_config=$source/tests/hil/data/simdrive-as-shipped.yaml start_bus "$dir"
"$build/src/jointd" --config "$no_heartbeat_config" >"$dir/jointd.out" 2>"$dir/jointd.log" &
jointd_pid=$!
mid_motion "$dir/candump.log"
kill -KILL "$jointd_pid"
wait "$jointd_pid" 2>/dev/null
sleep 1.5
stop_bus
last=$(grep -E 'node 1: [a-z ]+ -> [a-z ]+ \(statusword' "$dir/simdrive.log" | tail -1)
at_exit=$(grep -E 'node 1: at exit' "$dir/simdrive.log")
if grep -q ' 77F#' "$dir/candump.log"; then
  fail "sigkill_no_heartbeat: a master heartbeat on the bus with master_heartbeat_ms: 0"
elif echo "$last" | grep -qE -- '-> operation enabled ' && echo "$at_exit" | grep -qE 'operation enabled.*applied torque -?[1-9]'; then
  echo "ok     sigkill_no_heartbeat: without jointd's heartbeat the drive still applies torque 1.5 s after SIGKILL ($at_exit)"
else
  fail "sigkill_no_heartbeat: expected the drive still enabled with torque: '$last' / '$at_exit'"
fi
exit $((failures > 0))
