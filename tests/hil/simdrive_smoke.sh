#!/usr/bin/env bash
# simdrive_smoke.sh SIMDRIVE CONFIG RESULT_DIR: run through with-vcan with vcan0 up.
# Starts jointd-simdrive on vcan0 and plays the master with can-utils: NMT reset communication
# must give a boot-up, an SDO read of 0x6076 its answer, and after NMT start the SYNCs TPDO1 and
# TPDO2, with an RPDO1 (shutdown) showing in the statusword one SYNC later. Then SIGTERM must stop
# the drive with exit status 0. The whole bus (candump -L) and the drive's log are kept in
# RESULT_DIR as artifacts.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
simdrive=$1
config=$2
results=$3
mkdir -p "$results"
bus_log=$results/candump.log
drive_log=$results/simdrive.log
failures=0

start_candump "$bus_log" vcan0 || exit 1

"$simdrive" --config "$config" --interface vcan0 2>"$drive_log" &
drive_pid=$!

stop() {
  kill -TERM "$drive_pid" 2>/dev/null
  kill -TERM "$candump_pid" 2>/dev/null
}
trap stop EXIT

# expect_after LINE FRAME WHAT: FRAME (candump's ID#DATA) appears on the bus after line LINE of
# the log, within 5 s (the guest's timers jitter by milliseconds; this only bounds a failure).
expect_after() {
  local from=$1 frame=$2 what=$3
  for _ in $(seq 500); do
    if tail -n +"$((from + 1))" "$bus_log" | cut -d' ' -f3 | grep -qx "$frame"; then
      echo "ok     $what"
      return
    fi
    sleep 0.01
  done
  echo "FAILED $what: no $frame on vcan0"
  failures=$((failures + 1))
}
lines() { wc -l <"$bus_log"; }

expect_after 0 '701#00' "boot-up at power-on"

at=$(lines)
cansend vcan0 000#8201
expect_after "$at" '701#00' "NMT reset communication gives a boot-up"

at=$(lines)
cansend vcan0 601#4076600000000000
expect_after "$at" '581#4376600010270000' "SDO read of 0x6076 answers 10000 mN·m"

at=$(lines)
cansend vcan0 000#0101
expect_after "$at" '701#05' "NMT start: heartbeat operational"

at=$(lines)
cansend vcan0 080#
expect_after "$at" '181#7002000000000000' "SYNC: TPDO1 (switch on disabled, position 0, torque 0)"
expect_after "$at" '281#0000000000' "SYNC: TPDO2 (velocity 0, no mode)"

cansend vcan0 201#06000000
cansend vcan0 080#
at=$(lines)
cansend vcan0 080#
expect_after "$at" '181#3102000000000000' "RPDO1 shutdown: ready to switch on one SYNC later"

trap - EXIT
kill -TERM "$drive_pid"
wait "$drive_pid"
status=$?
if ((status == 0)); then
  echo "ok     SIGTERM: exit status 0"
else
  echo "FAILED SIGTERM: exit status $status"
  failures=$((failures + 1))
fi
stop_candump

echo "--- $drive_log"
cat "$drive_log"
echo "--- $bus_log"
cat "$bus_log"
((failures == 0))
