"""Checks that the arm fell after jointd's stop (paper_over_vcan.sh with ARM_RELEASED): each node's
position read by SDO after jointd's exit (the drives disabled and pre-operational, no SYNC, no
torque: the drive's own clock) against the last position it reported in operation enabled
(TPDO1 of docs/design.md's default mapping: statusword, position actual, torque actual).

check_arm_stopped.py CANDUMP_LOG

Held, a joint would read within an increment or two of that position; the arm stopped where its
moves end, away from every equilibrium, so every joint must have moved by more than kMoved_rad and
one by more than kFallen_rad.
"""
import math
import sys

kIncrement_rad = 2 * math.pi / 2**20  # config/hil-arm.yaml's increments_per_revolution
kMoved_rad = 1e-3
kFallen_rad = 0.05

tracked, after = {}, {}
for line in open(sys.argv[1]):
    _, iface, frame = line.split()
    cob, data = frame.split("#")
    cob = int(cob, 16)
    raw = bytes.fromhex(data)
    if 0x181 <= cob <= 0x1FF and len(raw) == 8:
        statusword = int.from_bytes(raw[0:2], "little")
        if statusword & 0x6F == 0x27:  # operation enabled
            tracked[(iface, cob - 0x180)] = int.from_bytes(raw[2:6], "little", signed=True) * kIncrement_rad
    elif 0x581 <= cob <= 0x5FF and data.upper().startswith("43646000"):
        after[(iface, cob - 0x580)] = int.from_bytes(raw[4:8], "little", signed=True) * kIncrement_rad
failures = 0


def check(ok, what):
    global failures
    print(("ok     " if ok else "FAILED ") + what)
    failures += 0 if ok else 1


check(len(after) > 0 and set(after) <= set(tracked),
      f"positions read after the stop from {len(after)} node(s), each tracked before it ({len(tracked)})")
moves = {key: abs(q - tracked[key]) for key, q in after.items() if key in tracked}
for (iface, node), moved in sorted(moves.items()):
    check(moved > kMoved_rad, f"{iface} node {node} after the stop: {after[(iface, node)]:.6f} rad, "
                              f"{moved:.2e} rad from its last tracked {tracked[(iface, node)]:.6f}: not held")
check(max(moves.values(), default=0.0) > kFallen_rad, f"the arm fell after the stop (largest move "
                                                       f"{max(moves.values(), default=0.0):.3f} rad > {kFallen_rad})")
sys.exit(1 if failures else 0)
