#!/usr/bin/env bash
# drives_status_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR: run through with-vcan with vcan0 up.
# The drives' fields in status over vcan (docs/drives.md, "Seeing the drives"): jointd in service
# mode (tests/hil/data/hil-service.yaml at a 50 ms period, feedback budget 30 ms) holds against
# jointd-simdrive in lock-step, which sends a warning EMCY 0x4310 at 2 s and answers the SYNC of
# 3 s 40 ms late (--inject warning, late_answer). While jointd runs, `jointctl drives --json` must
# show the drives alone: node 1 on vcan0, operation enabled with the warning bit, CST, error
# register 0x09, the last EMCY's code, text and age (against the EMCY's time on the bus), one
# warning, at least one EMCY and one late answer (the late TPDO seen on the bus), the latency;
# `jointctl drives` the same as text; the text summary at exit a line for the drive.
set -uo pipefail
# shellcheck source=lib.sh
source "$(dirname "$0")/lib.sh"
build=$1 source=$2 results=$3
mkdir -p "$results"
socket=/tmp/jointd-hil-drives.sock
ctl() { "$build/src/jointctl" --socket "$socket" "$@"; }
failures=0
fail() { echo "FAILED $*"; failures=$((failures + 1)); }

sed -e 's/^period_s: 0.001/period_s: 0.05/' "$source/tests/hil/data/simdrive-paper.yaml" >"$results/simdrive.yaml"
# The guest's stalls of tens of ms (two cores shared by many runs) miss an answer now and then:
# misses are counted here, not a fault.
sed -e 's/^control_period_s: 0.001/control_period_s: 0.05/' -e 's/feedback_budget_s: 0.2/feedback_budget_s: 0.03/' \
  -e 's/^  interface: vcan0$/  interface: vcan0\n  max_missed_syncs: 1000\n  max_missed_in_window: 999/' \
  -e "s|socket_path: .*|socket_path: $socket|" "$source/tests/hil/data/hil-service.yaml" >"$results/jointd.yaml"
grep -q '^period_s: 0.05' "$results/simdrive.yaml" && grep -q 'feedback_budget_s: 0.03' "$results/jointd.yaml" &&
  grep -q 'max_missed_syncs: 1000' "$results/jointd.yaml" ||
  { echo "FAILED the configs were not derived"; exit 1; }

start_candump "$results/candump.log" vcan0 || exit 1
"$build/src/jointd-simdrive" --config "$results/simdrive.yaml" --interface vcan0 \
  --inject '{kind: warning, at_s: 2.0, error_code: 0x4310}' --inject '{kind: late_answer, at_s: 3.0, delay_s: 0.04}' \
  2>"$results/simdrive.log" &
drive_pid=$!
sleep 0.2
"$build/src/jointd" --config "$results/jointd.yaml" >"$results/jointd.out" 2>"$results/jointd.log" &
jointd_pid=$!
trap 'kill -TERM $jointd_pid $drive_pid 2>/dev/null' EXIT

# Polls `jointctl drives --json` at 5 Hz (up to 60 s: the guest is slow) until the warning and a
# late answer are counted; the last reply in drives.json, the time it was asked in polled_at.
seen=0
for _ in $(seq 300); do
  date +%s.%N >"$results/polled_at"
  if ctl --json drives >"$results/drives.json" 2>/dev/null &&
    /usr/bin/python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))[0]["counters"]
sys.exit(not (d["warnings"] >= 1 and d["late_answers"] >= 1))' "$results/drives.json" 2>/dev/null; then
    seen=1
    break
  fi
  sleep 0.2
done
[ "$seen" -eq 1 ] && echo "ok     the warning and a late answer counted" ||
  fail "no warning and late answer in jointctl drives --json: $(cat "$results/drives.json")"
ctl drives >"$results/drives.txt"
kill -TERM "$jointd_pid"
wait "$jointd_pid"
status=$?
kill -TERM "$drive_pid"; wait "$drive_pid" 2>/dev/null
trap - EXIT
stop_candump
cat "$results/drives.json" "$results/drives.txt"
[ "$status" -eq 0 ] && echo "ok     SIGTERM: exit 0" || { fail "SIGTERM: exit $status"; cat "$results/jointd.log"; }

# The JSON against the drive's side: the EMCY and the late TPDO as the bus shows them.
/usr/bin/python3 - "$results/drives.json" "$(cat "$results/polled_at")" "$results/candump.log" <<'PY' || failures=$((failures + 1))
import json, re, sys
drives = json.load(open(sys.argv[1]))
polled_at = float(sys.argv[2])
frames = []  # (time, id, data) of vcan0
for line in open(sys.argv[3]):
    m = re.match(r"\((\d+\.\d+)\) vcan0 ([0-9A-F]{3})#([0-9A-F]*)", line)
    if m:
        frames.append((float(m.group(1)), m.group(2), m.group(3)))
bad = 0
def check(ok, what):
    global bad
    print(("ok     " if ok else "FAILED ") + what)
    bad += not ok
check(isinstance(drives, list) and len(drives) == 1, f"--json is the drives alone: {len(drives) if isinstance(drives, list) else type(drives).__name__}")
d = drives[0]
check(d["joint"] == "shoulder" and d["bus"] == "vcan0" and d["node"] == 1, f"joint, bus, node: {d['joint']} {d['bus']} {d['node']}")
check(d["power_state"] == "operation enabled" and d["statusword"] & 0x80 and d["mode_display"] == 10,
      f"operation enabled with the warning bit, CST: {d['power_state']}, 0x{d['statusword']:04X}, mode {d['mode_display']}")
check(d["error_register"] == 0x09, f"error register 0x{d['error_register']:02X} (0x09: generic, temperature)")
e = d["last_emcy"]
check(e is not None and e["code"] == 0x4310 and e["text"] == "temperature", f"last EMCY {e}")
emcys = [t for t, i, data in frames if i == "081" and data.startswith("1043")]
check(len(emcys) == 1, f"one EMCY 0x4310 on the bus: {len(emcys)}")
if emcys and e:
    expected = polled_at - emcys[0]
    check(abs(e["age_s"] - expected) < 1.0, f"its age {e['age_s']:.3f} s, the bus says {expected:.3f} s")
c = d["counters"]
check(c["warnings"] == 1 and c["emcys"] >= 1, f"warnings {c['warnings']} (1), EMCYs {c['emcys']} (>= 1)")
check(c["late_answers"] >= 1, f"late answers {c['late_answers']} (>= 1)")
check(d["latency_ms"]["enabling_max"] > 0, f"latency while enabling {d['latency_ms']['enabling_max']} ms")
# The drive's late answer: a TPDO1 39 ms or more after its SYNC, before the next SYNC.
late = 0
for k, (t, i, _) in enumerate(frames):
    if i != "080":
        continue
    for t2, i2, _ in frames[k + 1:]:
        if i2 == "080":
            break
        if i2 == "181":
            late += t2 - t >= 0.039
            break
check(late >= 1, f"TPDO1 at least 39 ms after its SYNC on the bus: {late} time(s)")
sys.exit(bad > 0)
PY
if grep -qE '^ +shoulder +vcan0 +1  operation enabled +0x[0-9A-F]{4} +10 0x09  0x4310 temperature, [0-9.]+ s ago$' \
  "$results/drives.txt" && grep -qE 'late [1-9][0-9]*, .*warnings 1;' "$results/drives.txt"; then
  echo "ok     jointctl drives: the warning and the late answer as text"
else
  fail "jointctl drives: $(cat "$results/drives.txt")"
fi
if grep -qE '^Drive shoulder +vcan0 node 1: .*last EMCY 0x4310 temperature, .*late [1-9][0-9]*, .*warnings 1;' \
  "$results/jointd.out"; then
  echo "ok     the text summary at exit: $(grep '^Drive ' "$results/jointd.out")"
else
  fail "no drive line in the text summary: $(tail -5 "$results/jointd.out")"
fi
exit $((failures > 0))
