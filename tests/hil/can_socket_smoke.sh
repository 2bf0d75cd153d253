#!/usr/bin/env bash
# can_socket_smoke.sh SMOKE_PROGRAM CANDUMP_LOG: run through with-vcan with vcan0 and vcan1 up.
# Runs the smoke program with vcan1 brought down and, beside it, candump -L vcan0, whose log
# (kept as an artifact) must show the three frames the program sent, in order.
set -euo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
smoke=$1
log=$2

ip link set down dev vcan1

# candump stops by itself after the three frames; -T (30 s without a frame) only bounds a failure.
start_candump "$log" vcan0 -n 3 -T 30000

status=0
"$smoke" vcan0 vcan1 || status=$?
wait "$candump_pid" || { echo "FAILED candump did not log three frames on vcan0"; status=1; }

echo "--- $log"
cat "$log"
expected=$'vcan0 080#\nvcan0 701#05\nvcan0 601#2F6060000A000000'
if [[ $(cut -d' ' -f2- "$log") == "$expected" ]]; then
  echo "ok     candump logged SYNC, heartbeat and SDO request"
else
  echo "FAILED candump log differs from:"$'\n'"$expected"
  status=1
fi
exit "$status"
