#!/usr/bin/env bash
# commission_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR JOINTD_CONFIG SIMDRIVE_CONFIG: run through
# with-vcan with vcan0 up. `jointd --commission JOINTD_CONFIG` against jointd-simdrive (friendly or
# as shipped) must exit 0 with its report, judged from the drive's side: the drive's log never
# shows operation enabled, and every RPDO1 on the bus (controlword, target torque: the default
# mapping) carries controlword 0 and torque 0.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3 jointd_config=$4 simdrive_config=$5
mkdir -p "$results"
failures=0
fail() { echo "FAILED $*"; failures=$((failures + 1)); }

start_candump "$results/candump.log" vcan0 || exit 1
"$build/src/jointd-simdrive" --config "$simdrive_config" --interface vcan0 2>"$results/simdrive.log" &
drive_pid=$!
sleep 0.5
"$build/src/jointd" --commission "$jointd_config" >"$results/commission.txt" 2>"$results/jointd.log"
status=$?
sleep 0.3
kill -TERM "$drive_pid"; wait "$drive_pid" 2>/dev/null
stop_candump
cat "$results/commission.txt"

if [ "$status" -eq 0 ]; then echo "ok     --commission: exit 0"; else fail "--commission: exit $status"; cat "$results/jointd.log"; fi
grep -q '^result: every drive can be driven by this config' "$results/commission.txt" && echo "ok     result line" ||
  fail "no result line"
grep -qE '^  SYNC -> TPDO     largest [0-9.]+ ms' "$results/commission.txt" && echo "ok     latency measured" ||
  fail "no latency"
if grep -q -- '-> operation enabled' "$results/simdrive.log"; then
  fail "the drive was enabled: $(grep -- '-> operation enabled' "$results/simdrive.log" | head -1)"
else
  echo "ok     the drive's log: never operation enabled"
fi
rpdos=$(grep -cE ' vcan0 201#' "$results/candump.log")
nonzero=$(grep -E ' vcan0 201#' "$results/candump.log" | grep -vcE '201#00000000$')
if [ "$rpdos" -gt 0 ] && [ "$nonzero" -eq 0 ]; then
  echo "ok     $rpdos RPDO1 frames, every one controlword 0 and torque 0"
else
  fail "$rpdos RPDO1 frames, $nonzero not controlword 0 / torque 0"
fi
exit $((failures > 0))
