#!/usr/bin/env bash
# startup_failures.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# jointd (config/hil-paper.yaml) against a bus where start-up cannot succeed:
#   no drive at all                 → boot-up timeout
#   the drive aborts the 0x6076 read → SDO abort with its code and text
#   the drive is stuck in fault     → enabling fails, naming the state
#   the drive's configuration (drives.md): not a CiA 402 device (0x1000), a mapping entry aborted,
#   a 0x60A9 velocity unit jointd does not know, 0x6076 = 0, 0x6061 never reaching 10
# Each must end with exit code 1 (start-up failure; the unknown unit: 2, a config error) and a message that says so, and no RPDO1
# with a non-zero torque may ever appear on the bus (candump -L logs kept as artifacts).
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
mkdir -p "$results"
config=$source/config/hil-paper.yaml
drive_config=$source/tests/hil/data/simdrive-paper.yaml

# scenario NAME EXPECTED_MESSAGE [simdrive --inject arguments ...]; "none" as the first injection
# means no drive runs at all.
scenario() {
  local name=$1 expected=$2; shift 2
  local dir=$results/$name
  mkdir -p "$dir"
  local drive_pid=
  start_candump "$dir/candump.log" vcan0 || { fail "$name: no bus log"; return; }
  if [ "${1:-}" != none ]; then
    local injections=()
    for i in "$@"; do injections+=(--inject "$i"); done
    "$build/src/jointd-simdrive" --config "${variant:-$drive_config}" --interface vcan0 "${injections[@]}" \
      2>"$dir/simdrive.log" &
    drive_pid=$!
    sleep 0.2
  fi
  "$build/src/jointd" --config "${jointd_config:-$config}" >"$dir/jointd.out" 2>"$dir/jointd.log"
  local status=$? want=${expect_status:-1}
  [ -n "$drive_pid" ] && kill -TERM "$drive_pid" && wait "$drive_pid" 2>/dev/null
  stop_candump
  if [ "$status" -eq "$want" ] && grep -qF -- "$expected" "$dir/jointd.log"; then
    echo "ok     $name: exit $want, '$expected'"
  else
    fail "$name: exit $status, expected $want and '$expected' in:"; cat "$dir/jointd.log"
  fi
  # The mapping in use is config/hil-paper.yaml's, docs/design.md's default: RPDO1 of node 1 is
  # 201#CCCCTTTT, torque TTTT little-endian. And by SDO (the safe start writes 0x6071 = 0): no
  # download to 0x6071 (601#2B717000... expedited 2 bytes, or any other size) with a non-zero value.
  if awk '{print $3}' "$dir/candump.log" | grep -E '^201#' | grep -vqE '^201#....0000$'; then
    fail "$name: a non-zero torque was sent:"; grep -E ' 201#' "$dir/candump.log" | grep -vE '#....0000$' | head
  elif awk '{print $3}' "$dir/candump.log" | grep -iE '^601#2[3-9A-F]716000' | grep -vqiE '^601#..716000(00)*$'; then
    fail "$name: a non-zero target torque was written by SDO:"; grep -iE ' 601#2.716000' "$dir/candump.log" | head
  else
    echo "ok     $name: no torque sent ($(grep -c ' 201#' "$dir/candump.log") RPDO1 frames, all zero torque;" \
         "$(grep -ciE ' 601#2.716000' "$dir/candump.log") SDO writes of 0x6071, all 0)"
  fi
}

# drive_variant NAME BEHAVIOUR: tests/hil/data/simdrive-paper.yaml with these behaviour keys
# (config/simdrive.yaml), written to the results.
drive_variant() {
  local file=$results/simdrive-$1.yaml
  grep -q '^behaviour:' "$source/tests/hil/data/simdrive-paper.yaml" &&
    { echo "FAILED drive_variant $1: simdrive-paper.yaml has a behaviour map of its own" >&2; return 1; }
  { cat "$source/tests/hil/data/simdrive-paper.yaml"; echo "behaviour: {$2}"; } >"$file"
  echo "$file"
}

scenario no_drive "no boot-up from node(s) 1 on vcan0" none
scenario sdo_abort "object 0x6076:00: SDO read aborted by the drive: general error (0x08000000)" \
  '{kind: sdo_abort, index: 0x6076, sub_index: 0, abort_code: 0x08000000}'
scenario stuck_in_fault "node 1 did not reach 'operation enabled': stuck in 'fault'" \
  '{kind: drive_fault, at_s: 0}' '{kind: refuse_fault_reset}'
# The drive's configuration refused (docs/drives.md): each before any PDO runs.
variant=$(drive_variant wrong_profile 'device_type: 0x00020191') \
  scenario wrong_profile "node 1: device type (0x1000) is 0x00020191: device profile 401, not 402 (a CiA 402 drive)"
scenario mapping_abort "node 1: object 0x1A00:03: SDO write of 1618411536 aborted by the drive: object cannot be mapped to the PDO (0x06040041)" '{kind: refuse_mapping, index: 0x6077, sub_index: 0, abort_code: 0x06040041}'
# An unknown velocity unit: jointd-simdrive reports in 0x60A9 only codes it can convert itself,
# which are the ones jointd knows; so the unknown code (rad/s, 0x00100300) is given in jointd's
# config (drive.velocity_unit), and refused before the bus is touched: a config error, exit 2.
sed 's/drive: {node_id: 1, increments_per_revolution: 1048576}/drive: {node_id: 1, increments_per_revolution: 1048576, velocity_unit: 0x00100300}/' \
  "$config" >"$results/hil-paper-unknown-unit.yaml"
jointd_config=$results/hil-paper-unknown-unit.yaml expect_status=2 \
  scenario unknown_unit "joints[0].drive.velocity_unit: 0x60A9 code 0x00100300 is not one jointd converts"
variant=$(drive_variant rated_torque_zero 'rated_torque_written_by_master: true') \
  scenario rated_torque_zero "node 1: motor rated torque (0x6076) is 0 mN·m"
scenario mode_never_reached "node 1: modes of operation display (0x6061) still reads 0 5 s after setting 0x6060 = 10" '{kind: mode_never_reached}'
exit $((failures > 0))
