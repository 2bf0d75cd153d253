#!/usr/bin/env bash
# commission_over_vcan.sh BUILD_DIR SOURCE_DIR RESULT_DIR JOINTD_CONFIG SIMDRIVE_CONFIG: run through
# with-vcan with vcan0 up. `jointd --commission JOINTD_CONFIG` against jointd-simdrive (friendly or
# as shipped) must exit 0 with its report, judged from the drive's side: the drive's log never
# shows operation enabled, and every RPDO1 on the bus (controlword, target torque: the default
# mapping) carries controlword 0 and torque 0; the mapping the report says the drive holds is the
# one its SDO answers on the bus carry (the read-back's uploads of 0x1600+k / 0x1A00+k), and the
# identity line names 0x1018's vendor-ID as the drive answered it.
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
# The read-back as the bus shows it: each upload answer (581#4x) of a mapping entry, in order.
/usr/bin/python3 - "$results/commission.txt" "$results/candump.log" <<'PY' || failures=$((failures + 1))
import re, sys
report = open(sys.argv[1]).read()
held = {}  # "0x1A00:01" -> "0x6041:00/16"
for m in re.finditer(r"^  mapping held     ([RT])PDO(\d) \S+ type \d+: (.*)$", report, re.M):
    base = (0x1600 if m.group(1) == "R" else 0x1A00) + int(m.group(2)) - 1
    for sub, entry in enumerate(m.group(3).split(), 1):
        held[f"0x{base:04X}:{sub:02X}"] = entry
answers = {}
vendor = None
for line in open(sys.argv[2]):
    m = re.search(r" vcan0 581#(4[0-9A-F])([0-9A-F]{2})([0-9A-F]{2})([0-9A-F]{2})([0-9A-F]{8})$", line)
    if not m:
        continue
    index = int(m.group(3) + m.group(2), 16)
    sub = int(m.group(4), 16)
    value = int.from_bytes(bytes.fromhex(m.group(5)), "little")
    if 0x1600 <= index <= 0x1A03 and sub >= 1:
        answers[f"0x{index:04X}:{sub:02X}"] = f"0x{value >> 16:04X}:{(value >> 8) & 0xFF:02X}/{value & 0xFF}"
    if index == 0x1018 and sub == 1:
        vendor = value
bad = [f"{k}: report {v}, bus {answers.get(k)}" for k, v in held.items() if answers.get(k) != v]
ok = held and not bad
print(("ok     " if ok else "FAILED ") + f"the mapping held, {len(held)} entries, as the drive's SDO answers on the bus carry them" + ("" if ok else ": " + "; ".join(bad) if held else ": no 'mapping held' line"))
identity = re.search(r"^  device           .*; identity \(0x1018\) vendor-ID (0x[0-9A-F]{8})", report, re.M)
ok_id = identity is not None and vendor is not None and int(identity.group(1), 16) == vendor
print(("ok     " if ok_id else "FAILED ") + f"identity: the report's vendor-ID {identity.group(1) if identity else None}, the bus's {vendor if vendor is None else f'0x{vendor:08X}'}")
sys.exit(not (ok and ok_id))
PY
exit $((failures > 0))
