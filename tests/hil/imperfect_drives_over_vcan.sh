#!/usr/bin/env bash
# imperfect_drives_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR SCENARIO...: run through with-vcan
# with vcan0 up. jointd against jointd-simdrive with a real bus's imperfections (docs/hil.md), one
# run per SCENARIO, judged from jointd's summary, the drive's log and the bus log (candump -L):
#   lossy            synchronous TPDOs of one SYNC in 200 (and 0.2 % at random) not sent, TPDO1 of
#                    one SYNC in 70 twice       → completes, tracking within the paper run's bound
#   padded           every TPDO with DLC 8      → the same
#   event-only       the compact mapping; the drive's event-driven statusword only on a change,
#                    its heartbeat only on its period → the same
#   strict-watchdog  20 ms SYNC period, the drive's SYNC consumer at 1.5 × 0x1006 (30 ms) →
#                    the same, and no EMCY 0x8100 on the bus
#   late             TPDOs 0.3–1 ms after their SYNC → the same
#   reboot           the drive reboots 1.0 s after NMT start → exit 4, drive_rebooted
#   misses           no answer to 5 consecutive SYNCs from 1.0 s → exit 5, feedback_lost within
#                    can.max_missed_syncs (3) ticks of the first unanswered SYNC
# The completing runs also check that the stop leaves no EMCY on the drive (1 s after jointd's
# exit) and report the largest SYNC gap (paper_over_vcan.sh). Every run is the paper's move with a
# 1 s dwell (config/hil-paper.yaml otherwise): 2701 ticks, to keep the guest time short.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
shift 3
mkdir -p "$results"
data=$source/tests/hil/data

# jointd_config NAME SED_SCRIPT: config/hil-paper.yaml with a 1 s dwell and SED_SCRIPT applied.
jointd_config() {
  local out=$results/hil-$1.yaml
  sed -e 's/dwell_s: 2.5/dwell_s: 1.0/' -e "$2" "$source/config/hil-paper.yaml" >"$out"
  echo "$out"
}

# completes NAME JOINTD_CONFIG DRIVE_CONFIG [ENV=VALUE...]: the run completes as the paper's does.
completes() {
  local name=$1 config=$2 drive=$3
  shift 3
  env CHECK_CLEAN_STOP=1 "$@" "$source/tests/hil/paper_over_vcan.sh" "$build" "$source" \
    "$results/$name" "$config" "$drive" 2.6e-4 || fail "$name: see above"
}

# stops NAME EXIT LOG_FRAGMENT INJECTION: the run ends with that fault, named in jointd's log.
stops() {
  local name=$1 exit=$2 fragment=$3 injection=$4 dir=$results/$1
  mkdir -p "$dir"
  start_candump "$dir/candump.log" vcan0 -r 8388608 || fail "$name: no bus log"
  "$build/src/jointd-simdrive" --config "$data/simdrive-paper.yaml" --interface vcan0 \
    --inject "$injection" 2>"$dir/simdrive.log" &
  local drive_pid=$!
  sleep 0.2
  "$build/src/jointd" --config "$(jointd_config "$name" '')" --summary-json "$dir/summary.json" \
    >"$dir/jointd.out" 2>"$dir/jointd.log"
  local status=$?
  kill -TERM "$drive_pid" 2>/dev/null
  wait "$drive_pid" 2>/dev/null
  stop_candump
  if [ "$status" -eq "$exit" ] && grep -qF -- "$fragment" "$dir/jointd.log"; then
    echo "ok     $name: exit $status, '$fragment'"
  else
    fail "$name: exit $status (expected $exit and '$fragment' in the log):"
    cat "$dir/jointd.log"
  fi
  /usr/bin/python3 "$source/tests/hil/check_sync_gaps.py" "$dir/candump.log" 0.001 \
    "${HIL_SYNC_GAP_ALLOWANCE_S:-report}" vcan0 || fail "$name: SYNC gap"
}

for scenario in "$@"; do
  case $scenario in
    lossy) completes lossy "$(jointd_config lossy '')" "$data/simdrive-lossy.yaml" LOSSY=1 ;;
    padded) completes padded "$(jointd_config padded '')" "$data/simdrive-padded.yaml" ;;
    event-only)
      completes event-only \
        "$(jointd_config event-only 's/drive: {node_id: 1,/drive: {node_id: 1, mapping: compact,/')" \
        "$data/simdrive-event-only.yaml" ;;
    strict-watchdog)
      completes strict-watchdog \
        "$(jointd_config strict-watchdog 's/^control_period_s: 0.001/control_period_s: 0.02/; s/feedback_budget_s: 0.2 /feedback_budget_s: 0.015/')" \
        "$data/simdrive-strict-watchdog.yaml"
      # Up to the stop (the last 201#0F00..., enable operation); after it, check_clean_stop.py.
      log=$results/strict-watchdog/candump.log
      stop_line=$(grep -nE ' vcan0 201#0F00' "$log" | tail -1 | cut -d: -f1)
      if [ -z "$stop_line" ] || head -n "$stop_line" "$log" | grep -qiE ' vcan0 081#0081'; then
        fail "strict-watchdog: the drive's SYNC consumer timed out during the run (EMCY 0x8100), or it was never enabled"
      else
        echo "ok     strict-watchdog: no EMCY 0x8100 from the drive's 30 ms SYNC consumer up to the stop"
      fi ;;
    late) completes late "$(jointd_config late '')" "$data/simdrive-late.yaml" ;;
    reboot)
      stops reboot 4 "drive_rebooted" '{kind: reboot, at_s: 1.0}'
      # A boot-up (701#00) after the drive was enabled (201#0F00...): the reboot, not the start's.
      if awk '$3 ~ /^201#0F00/ { enabled = 1 } enabled && $3 == "701#00" { found = 1 } END { exit !found }' \
        "$results/reboot/candump.log"; then
        echo "ok     reboot: the drive's boot-up mid-run is on the bus"
      else
        fail "reboot: no boot-up (701#00) on the bus after the drive was enabled"
      fi ;;
    misses)
      stops misses 5 "feedback_lost" '{kind: malformed_frame, at_s: 1.0, frame: no_answer, count: 5}'
      /usr/bin/python3 "$source/tests/hil/check_fault_run.py" silent "$results/misses/candump.log" 3 ||
        fail "misses: bus check" ;;
    *) fail "unknown scenario '$scenario'" ;;
  esac
done
exit $((failures > 0))
