#!/usr/bin/env bash
# arm_released.sh BUILD_DIR SOURCE_DIR RESULT_DIR SIMDRIVE_CONFIG IFACE...
# Run through with-vcan with the interfaces up (paper_over_vcan.sh runs it after the arm's tracking
# run when ARM_RELEASED is set). Powers on one jointd-simdrive with SIMDRIVE_CONFIG (a coupled arm
# whose nodes name their interfaces, at rest away from equilibrium) and never sends SYNC: the arm
# is on the drive's own clock from power-on. Reads every node's position actual (0x6064) by SDO,
# ROUNDS times (default 2), and passes when each reading is the in-process integration of the same
# arm (arm_fall) within the reading's time window on the bus log, and the arm fell
# (check_arm_fall.py). The bus log is RESULT_DIR/candump-released.log.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3 simdrive_config=$4
shift 4
mkdir -p "$results"
bus_log=$results/candump-released.log
start_candump "$bus_log" "$*" || exit 1
"$build/src/jointd-simdrive" --config "$simdrive_config" 2>"$results/simdrive-released.log" &
drive_pid=$!
trap 'kill -TERM $drive_pid $candump_pid 2>/dev/null' EXIT
sleep 0.3  # boot-up sent
for _ in $(seq "${ROUNDS:-2}"); do
  read_positions "$simdrive_config"
  sleep 0.2
done
sleep 0.2
kill -TERM $drive_pid 2>/dev/null
wait $drive_pid 2>/dev/null
stop_candump
/usr/bin/python3 "$source/tests/hil/check_arm_fall.py" "$simdrive_config" "$build/tests/hil/arm_fall" "$bus_log"
