#!/usr/bin/env bash
# flood_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR JOINTD_CONFIG SIMDRIVE_CONFIG BOUND_RAD
# Run through with-vcan with vcan0 up: jointd tracks the paper's trajectory against jointd-simdrive
# (lock-step) on vcan0 while cangen floods the bus with bad frames:
#   - random COB-IDs over the whole 11-bit space with random data of 3 bytes, from three cangen
#     processes: a length no object of the default mapping has (NMT 2, SYNC 0, EMCY/TPDO1/SDO 8,
#     RPDO1 4, TPDO2 5, heartbeat 1) and shorter than every TPDO, so none of them can pass for a
#     real frame (a TPDO longer than its mapping is used, as lely does: 6 or 7 random bytes on
#     0x281 are a padded TPDO2 and can trip a velocity limit);
#   - the COB-IDs of node 1 and the broadcast objects, each with a wrong length, both directions:
#     what the master receives (TPDO1, TPDO2, EMCY, heartbeat, SDO response) and what the drive
#     receives (RPDO1, SDO request, SYNC with a byte, NMT with one byte).
# (Well-formed frames on those COB-IDs cannot be told from the real ones on CAN, which has no
# sender addresses: docs/faults.md, "Bad input", says what they do.) Passes when jointd either
# completes with tracking within BOUND_RAD of the offline simulator, or stops with a clear fault
# (exit 4 or 5, or 1 at start-up); never a crash; the drive ends without torque; the master
# counted the bad frames. Artifacts: jointd's log and summary, the drive's log (no candump: it
# could not keep up with the flood in the guest and only took CPU from the others).
set -uo pipefail
build=$1 source=$2 results=$3 jointd_config=$4 simdrive_config=$5 bound=$6
mkdir -p "$results"

"$build/src/jointd-simdrive" --config "$simdrive_config" --interface vcan0 2>"$results/simdrive.log" &
drive_pid=$!
flood_pids=()
trap 'kill -TERM "${flood_pids[@]}" $drive_pid 2>/dev/null' EXIT
sleep 0.2  # the drive's socket is bound before the master resets it

# -i: a full transmit queue drops the frame and goes on (the flood never stops for it). The gaps:
# the guest has one CPU that every process shares and makes each system call costly; see
# docs/faults.md for what faster floods do there.
: "${FLOOD_RANDOM_GAP_MS:=10}" "${FLOOD_OWN_GAP_MS:=20}"
for length in ${FLOOD_RANDOM_LENGTHS:-3 3 3}; do  # "r": random lengths too (docs/faults.md)
  cangen vcan0 -I r -L "$length" -D r -g "$FLOOD_RANDOM_GAP_MS" -i &
  flood_pids+=($!)
done
for id_length in 181:4 281:2 081:1 701:2 581:5 201:2 601:4 080:1 000:1; do
  cangen vcan0 -I "${id_length%:*}" -L "${id_length#*:}" -D r -g "$FLOOD_OWN_GAP_MS" -i &
  flood_pids+=($!)
done

"$build/src/jointd" --config "$jointd_config" --summary-json "$results/summary.json" \
  >"$results/jointd.out" 2>"$results/jointd.log"
status=$?
kill -TERM "${flood_pids[@]}" 2>/dev/null
wait "${flood_pids[@]}" 2>/dev/null
kill -TERM "$drive_pid"
wait "$drive_pid" 2>/dev/null
trap - EXIT

"$build/src/jointsim" --config "$jointd_config" --format json >"$results/offline.json" || exit 1
/usr/bin/python3 "$source/tests/hil/check_flood_run.py" "$status" "$results" "$bound"
