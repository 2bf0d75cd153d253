#!/usr/bin/env bash
# service_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# jointd in service mode (tests/hil/data/hil-service.yaml) against jointd-simdrive in lock-step:
# it must hold, show its drive in status and `jointctl drives` (enabled, CST, its latency), take
# `jointctl move --joint 0 --to 0.5 --in 1.0`, reach 0.5 rad to within the CAN units'
# quantisation (2.6e-4 rad, docs/hil.md; 1e-3 allowed), hold, then stop on SIGTERM with exit 0
# and the drive torque-free.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
mkdir -p "$results"
socket=/tmp/jointd-hil-service.sock
ctl() { "$build/src/jointctl" --socket "$socket" "$@"; }

"$build/src/jointd-simdrive" --config "$source/tests/hil/data/simdrive-paper.yaml" --interface vcan0 \
  2>"$results/simdrive.log" &
drive_pid=$!
sleep 0.2
"$build/src/jointd" --config "$source/tests/hil/data/hil-service.yaml" >"$results/jointd.out" 2>"$results/jointd.log" &
jointd_pid=$!
trap 'kill -TERM $jointd_pid $drive_pid 2>/dev/null' EXIT

# state_is STATE: polls status at 5 Hz for up to 30 s (the guest is slow).
state_is() {
  for _ in $(seq 150); do
    ctl --json status 2>/dev/null | grep -q "\"state\":\"$1\"" && return 0
    sleep 0.2
  done
  return 1
}
position() { ctl --json status | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["joints"][0]["position_rad"])'; }

if state_is holding; then echo "ok     holding after start-up"; else fail "never holding:"; cat "$results/jointd.log"; fi
# The drive as status shows it: enabled in CST, its latency measured while enabling.
drive=$(ctl --json status | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)["drives"][0]
ok = d["node"] == 1 and d["power_state"] == "operation enabled" and d["mode_display"] == 10 and d["latency_ms"]["enabling_max"] > 0
print(("ok " if ok else "bad ") + json.dumps(d))')
case "$drive" in ok*) echo "ok     status drives: ${drive#ok }" ;; *) fail "status drives: $drive" ;; esac
if ctl drives | grep -qE '^ +shoulder +vcan0 +1  operation enabled +0x[0-9A-F]{4} +10 '; then
  echo "ok     jointctl drives"
else
  fail "jointctl drives: $(ctl drives)"
fi
if ctl move --joint 0 --to 0.5 --in 1.0; then echo "ok     move accepted"; else fail "move refused"; fi
state_is moving && echo "ok     moving"
if state_is holding; then echo "ok     holding after the move"; else fail "the move did not end"; fi
sleep 0.5
at=$(position)
if /usr/bin/python3 -c "import sys; sys.exit(abs($at - 0.5) > 1e-3)"; then
  echo "ok     at $at rad (target 0.5)"
else
  fail "at $at rad, not within 1e-3 of 0.5"
fi
kill -TERM "$jointd_pid"
wait "$jointd_pid"
status=$?
if [ "$status" -eq 0 ]; then echo "ok     SIGTERM: exit 0"; else fail "SIGTERM: exit $status"; cat "$results/jointd.log"; fi
sleep 0.3
kill -TERM "$drive_pid"; wait "$drive_pid" 2>/dev/null
last=$(grep -E 'node 1: [a-z ]+ -> [a-z ]+ \(statusword' "$results/simdrive.log" | tail -1)
if echo "$last" | grep -qE -- '-> (switch on disabled|quick stop active) '; then
  echo "ok     the drive ended torque-free ($last)"
else
  fail "the drive's last state: '$last'"
fi
exit $((failures > 0))
