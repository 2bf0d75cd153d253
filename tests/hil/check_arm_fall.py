"""Checks that a simulated arm left without SYNC and torque falls as the same arm integrated
in-process says (tests/hil/arm_released.sh).

check_arm_fall.py SIMDRIVE_CONFIG ARM_FALL CANDUMP_LOG

The drive's own clock starts at power-on, just before its nodes' boot-up frames (each interface's
thread powers its nodes on; the clock starts at the last of them), and advances the arm one period
at a time (hal/simdrive/arm_plant.hpp); an SDO answer reports the position of the last whole period
before the drive took the request. So a reading answered at t_answer to a request sent at
t_request shows the arm at a time within [t_request - t_last_boot - period,
t_answer - t_first_boot + kBootSlack_s] of its release, and must lie within the
reference's positions over that window, widened by one increment each side (the drive rounds to
increments, ±1/2, as the reference's endpoints do not). A reading whose window is longer than kMaxWindow_s (the guest
took that long to answer) is printed, not judged: over it a spinning wrist covers radians; each
joint needs at least one judged reading. The arm must also have fallen: a joint
whose reference moved by more than kFallen_rad at its last reading moved in the drive's too.
"""
import math
import os
import re
import subprocess
import sys

kBootSlack_s = 0.010  # power-on to the first boot-up frame on the bus
kFallen_rad = 0.05
kMaxWindow_s = 0.2

config_path, arm_fall, bus_log = sys.argv[1:4]
text = open(config_path).read()
period_s = float(re.search(r"^period_s: *([0-9.e+-]+)", text, re.M).group(1))
substeps = int(re.search(r"^plant_substeps: *([0-9]+)", text, re.M).group(1))
arm = re.search(r"^arm: *\{urdf: *([^,]+), *base_link: *([^,]+), *tip_link: *([^,}]+)\}", text, re.M)
urdf = os.path.join(os.path.dirname(config_path), arm.group(1).strip())
nodes = []  # (iface, node_id, joint, initial_rad, increments_per_revolution), the config's order
for m in re.finditer(r"\{interface: *(\w+), *node_id: *(\d+), *joint: *(\w+),[^}]*?increments_per_revolution: *(\d+),"
                     r"\s*initial_position_rad: *([0-9.e+-]+)\}", text):
    nodes.append((m.group(1), int(m.group(2)), m.group(3), float(m.group(5)), int(m.group(4))))
failures = 0


def check(ok, what):
    global failures
    print(("ok     " if ok else "FAILED ") + what)
    failures += 0 if ok else 1


# The bus log: the first boot-up, and each SDO read of 0x6064 with its answer.
boots = []
requests = {}  # (iface, node) -> time of the last read request
readings = []  # (iface, node, t_request, t_answer, increments)
for line in open(bus_log):
    stamp, iface, frame = line.split()
    t = float(stamp.strip("()"))
    cob, data = frame.split("#")
    cob = int(cob, 16)
    if 0x701 <= cob <= 0x77F and data == "00":
        boots.append(t)
    elif 0x601 <= cob <= 0x67F and data.upper().startswith("40646000"):
        requests[(iface, cob - 0x600)] = t
    elif 0x581 <= cob <= 0x5FF and data.upper().startswith("43646000"):
        key = (iface, cob - 0x580)
        raw = int.from_bytes(bytes.fromhex(data[8:16]), "little", signed=True)
        if key in requests:
            readings.append((iface, key[1], requests.pop(key), t, raw))
check(len(boots) > 0, f"the drive's boot-ups are on the bus ({len(boots)}, "
                      f"{(max(boots) - min(boots)) * 1e3 if boots else 0:.1f} ms apart)")
check(len(nodes) > 0, f"{len(nodes)} nodes in {config_path}")
if failures:
    sys.exit(1)

t_boot, t_last_boot = min(boots), max(boots)
last_s = max(r[3] for r in readings) - t_boot + 1.0 if readings else 1.0
initial = {n[2]: n[3] for n in nodes}
out = subprocess.run([arm_fall, urdf, arm.group(2).strip(), arm.group(3).strip(), str(period_s), str(substeps),
                      f"{last_s:.3f}"] + [repr(initial[name]) for name in [n[2] for n in nodes]],
                     check=True, capture_output=True, text=True).stdout.split("\n")
names = out[0].split()[1:]
check(names == [n[2] for n in nodes], f"the config's nodes are the URDF's chain, in order ({', '.join(names)})")
reference = [[float(v) for v in row.split()[1:]] for row in out[1:] if row]

check(len(readings) >= len(nodes), f"{len(readings)} position readings answered by SDO")
latest = {}
for iface, node_id, t_request, t_answer, raw in readings:
    j = next(i for i, n in enumerate(nodes) if n[0] == iface and n[1] == node_id)
    inc_rad = 2 * math.pi / nodes[j][4]
    q = raw * inc_rad
    first = max(0, int((t_request - t_last_boot - period_s) / period_s))
    last = min(len(reference) - 1, int(math.ceil((t_answer - t_boot + kBootSlack_s) / period_s)))
    window = [reference[k][j] for k in range(first, last + 1)]
    low, high = min(window) - inc_rad, max(window) + inc_rad
    what = (f"{nodes[j][2]} ({iface} node {node_id}) at {t_answer - t_boot:.3f} s after boot-up: {q:.6f} rad, "
            f"the integrated arm {low + inc_rad:.6f}..{high - inc_rad:.6f} rad over periods {first}..{last}")
    if (last - first) * period_s > kMaxWindow_s:
        print(f"not judged: {what} (answered {(t_answer - t_request) * 1e3:.0f} ms after the request)")
        continue
    check(low <= q <= high, what)
    latest[j] = (q, reference[last][j])
check(len(latest) == len(nodes), f"{len(latest)} of {len(nodes)} joints with a reading judged (a window of at most "
                                 f"{kMaxWindow_s} s)")
moved = [j for j, (q, ref) in latest.items() if abs(ref - nodes[j][3]) > kFallen_rad]
check(len(moved) > 0, f"the integrated arm fell ({len(moved)} joint(s) moved by more than {kFallen_rad} rad)")
for j in moved:
    q, ref = latest[j]
    check(abs(q - nodes[j][3]) > kFallen_rad,
          f"{nodes[j][2]} fell, not held: {nodes[j][3]:.6f} -> {q:.6f} rad (integrated {ref:.6f})")
sys.exit(1 if failures else 0)
