#!/usr/bin/env bash
# drives_walk_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR PROFILE PERIOD_S: run through with-vcan
# with vcan0 up. A new user's walk through docs/drives.md, "Bringing up a new drive, step by step",
# against jointd-simdrive (PROFILE friendly: config/simdrive.yaml, as-shipped:
# config/simdrive-as-shipped.yaml, both at PERIOD_S), each step judged as the docs say:
#   1. the drive's EDS (jointd-simdrive --write-eds) and the config docs/drives.md shows;
#   2. jointd --check-config: valid, the EDS's default mapping beside jointd's (as shipped: first
#      without drive.rated_torque_mnm, which the EDS's 0x6076 DefaultValue=0 asks for, then with it);
#   3. jointd --commission: exit 0 and its result line; from the drive's side nothing enabled (its
#      log) and every RPDO1 on the bus controlword 0, torque 0;
#   4. jointd in service mode: `jointctl status` holding, `jointctl drives` the drive in operation
#      enabled in CST, and the drive's log says operation enabled;
#   5. `jointctl move --joint shoulder --to 0.2 --in 1.0`: started, then holding at 0.2 rad as
#      jointctl and the drive's own TPDO1 position on the bus say; SIGTERM: exit 0, the drive
#      torque-free.
# The guest's allowances (docs/hil.md): no SCHED_FIFO, the drives' heartbeat at 1 s, a feedback
# budget of 3/4 of the period, and overruns and missed answers counted, not a fault (the guest
# stalls for tens of ms).
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3 profile=$4 period=$5
mkdir -p "$results"
cd "$results" || exit 1
socket=/tmp/jointd-hil-walk-$profile.sock
ctl() { "$build/src/jointctl" --socket "$socket" "$@"; }
failures=0
ok() { echo "ok     $*"; }
fail() { echo "FAILED $*"; failures=$((failures + 1)); }
check() { # check WHAT COMMAND...: ok or FAILED by the command's status
  local what=$1
  shift
  if "$@"; then ok "$what"; else fail "$what"; fi
}

case $profile in
  friendly) simdrive_source=$source/config/simdrive.yaml ;;
  as-shipped) simdrive_source=$source/config/simdrive-as-shipped.yaml ;;
  *) echo "FAILED unknown profile $profile"; exit 1 ;;
esac
# The drive at the period, its SYNC watchdog (sync_timeout_s: 100 periods at 1 ms) the same 100
# periods.
sync_timeout=$(/usr/bin/python3 -c "print(min(60.0, 100 * $period))")
sed -e "s/^period_s: 0.001/period_s: $period/" -e "s/^sync_timeout_s: 0.1$/sync_timeout_s: $sync_timeout/" \
  "$simdrive_source" >simdrive.yaml
grep -q "^period_s: $period" simdrive.yaml && grep -q "^sync_timeout_s: $sync_timeout$" simdrive.yaml ||
  { echo "FAILED the drive's config was not derived"; exit 1; }
budget=$(/usr/bin/python3 -c "print('%g' % (0.75 * $period))")

# 1. The EDS and the config.
"$build/src/jointd-simdrive" --config simdrive.yaml --write-eds drive.eds 2>write-eds.log
check "jointd-simdrive --write-eds: exit 0, drive.eds written" test -s drive.eds
write_config() { # write_config [DRIVE_KEYS]: run.yaml as docs/drives.md shows it
  cat >run.yaml <<EOF
controller: combined
control_period_s: $period
mode: service
realtime: {policy: none}
overrun: {max_consecutive: 0, max_in_window: 0}
backend: can
can: {interface: vcan0, virtual: true, heartbeat_producer_ms: 1000, feedback_budget_s: $budget,
      max_missed_syncs: 50, max_missed_in_window: 500}
service: {socket_path: $socket}
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 10.0, min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
    drive: {node_id: 1, increments_per_revolution: 1048576, eds: drive.eds$1}
EOF
}

# 2. --check-config.
write_config ""
"$build/src/jointd" --check-config run.yaml >check.txt 2>&1
status=$?
cat check.txt
check "--check-config: exit 0 ($status), valid" grep -q '^run.yaml: valid$' check.txt
check "--check-config: the EDS's default mapping beside jointd's" \
  grep -q '^  jointd: TPDO1 0x181 type 1: 0x6041:00/16 0x6064:00/32 0x6077:00/16$' check.txt
note="[6076] 'Motor rated torque' has DefaultValue=0"
if [ "$profile" = as-shipped ]; then
  check "--check-config: the EDS says the drive needs drive.rated_torque_mnm" grep -qF "$note" check.txt
  write_config ", rated_torque_mnm: 10000"
  "$build/src/jointd" --check-config run.yaml >check-rated.txt 2>&1
  check "--check-config with drive.rated_torque_mnm: valid, nothing more asked" \
    eval "grep -q '^run.yaml: valid$' check-rated.txt && ! grep -qF \"$note\" check-rated.txt"
else
  check "--check-config: nothing asked about 0x6076" eval "! grep -qF '[6076]' check.txt"
fi

# 3. --commission, with the drive on the bus.
start_candump candump-commission.log vcan0 || exit 1
"$build/src/jointd-simdrive" --config simdrive.yaml --interface vcan0 2>simdrive.log &
drive_pid=$!
trap 'kill -TERM $drive_pid ${jointd_pid:-} 2>/dev/null' EXIT
sleep 0.5
"$build/src/jointd" --commission run.yaml >commission.txt 2>commission.log
status=$?
sleep 0.3
stop_candump
cat commission.txt
check "--commission: exit 0 ($status)" test "$status" -eq 0
check "--commission: result line" grep -q '^result: every drive can be driven by this config' commission.txt
commission_lines=$(wc -l <simdrive.log)
check "--commission: the drive's log never says operation enabled" \
  eval "! grep -q -- '-> operation enabled' simdrive.log"
rpdos=$(grep -cE ' vcan0 201#' candump-commission.log)
other=$(grep -E ' vcan0 201#' candump-commission.log | grep -vcE '201#00000000$')
check "--commission: $rpdos RPDO1 frames, $other not controlword 0 / torque 0" \
  test "$rpdos" -gt 0 -a "$other" -eq 0

# 4. Service mode: holding, the drive in jointctl drives.
start_candump candump-service.log vcan0 || exit 1
"$build/src/jointd" --config run.yaml >jointd.out 2>jointd.log &
jointd_pid=$!
state_is() { # state_is STATE: polls status at 5 Hz for up to 60 s (the guest is slow)
  local now
  for _ in $(seq 300); do
    now=$(ctl --json status 2>/dev/null)
    grep -q "\"state\":\"$1\"" <<<"$now" && return 0
    grep -q '"state":"faulted"' <<<"$now" && { echo "$now"; return 1; }
    kill -0 "$jointd_pid" 2>/dev/null || return 1
    sleep 0.2
  done
  return 1
}
check "service mode: jointctl status says holding" state_is holding
ctl status | tee status.txt
ctl drives | tee drives.txt
check "jointctl drives: node 1 on vcan0 in operation enabled, CST" \
  grep -qE '^ +shoulder +vcan0 +1  operation enabled +0x[0-9A-F]{4} +10 ' drives.txt
check "the drive's log: operation enabled after the commissioning" \
  eval "tail -n +$((commission_lines + 1)) simdrive.log | grep -q -- '-> operation enabled'"

# 5. The move.
ctl move --joint shoulder --to 0.2 --in 1.0 | tee move.txt
check "jointctl move --joint shoulder --to 0.2 --in 1.0: $(cat move.txt)" grep -q '^move started as #1, ' move.txt
# Holding again once the move is over (a status poll in the loaded guest can take longer than the
# move, so "moving" itself may never be seen): the move's end is its id gone from status.
held_after_move() {
  local now
  for _ in $(seq 300); do
    now=$(ctl --json status 2>/dev/null)
    /usr/bin/python3 -c 'import json, sys; s = json.loads(sys.argv[1]); sys.exit(not (s["state"] == "holding" and s["move"] is None))' \
      "$now" 2>/dev/null && return 0
    grep -q '"state":"faulted"' <<<"$now" && { echo "$now"; return 1; }
    sleep 0.2
  done
  return 1
}
check "holding after the move" held_after_move
sleep 1
at=$(ctl --json status | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["joints"][0]["position_rad"])')
check "jointctl status: at $at rad (0.2 within 2e-3)" /usr/bin/python3 -c "import sys; sys.exit(abs($at - 0.2) > 2e-3)"
ctl drives | tee drives-after.txt
kill -TERM "$jointd_pid"
wait "$jointd_pid"
status=$?
unset jointd_pid
check "SIGTERM: exit 0 ($status)" test "$status" -eq 0
[ "$status" -eq 0 ] || tail -20 jointd.log
sleep 0.3
kill -TERM "$drive_pid"
wait "$drive_pid" 2>/dev/null
trap - EXIT
stop_candump
# The drive's side of the move: its last TPDO1 position while enabled (181#ssss pppppppp ...,
# statusword with operation enabled) in radians, and torque frames beyond zero.
/usr/bin/python3 - candump-service.log <<'PY' || failures=$((failures + 1))
import math, re, sys
position = None
torques = 0
for line in open(sys.argv[1]):
    m = re.search(r" vcan0 (181|201)#([0-9A-F]+)$", line)
    if not m:
        continue
    data = bytes.fromhex(m.group(2))
    if m.group(1) == "181" and (int.from_bytes(data[0:2], "little") & 0x6F) == 0x27:
        position = int.from_bytes(data[2:6], "little", signed=True) * 2 * math.pi / 1048576
    if m.group(1) == "201" and int.from_bytes(data[2:4], "little", signed=True) != 0:
        torques += 1
ok = position is not None and abs(position - 0.2) < 2e-3 and torques > 0
print(("ok     " if ok else "FAILED ") + f"the drive's side: last position in operation enabled {position} rad (0.2 within 2e-3), {torques} RPDO1 frames with torque")
sys.exit(not ok)
PY
last=$(grep -E 'node 1: [a-z ]+ -> [a-z ]+ \(statusword' simdrive.log | tail -1)
check "the drive ended torque-free ($last)" eval "echo \"\$last\" | grep -qE -- '-> (switch on disabled|quick stop active) '"
exit $((failures > 0))
