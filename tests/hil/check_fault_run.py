#!/usr/bin/python3
"""check_fault_run.py SCENARIO CANDUMP_LOG BOUND_TICKS: judges one fault-injection run of
faults_over_vcan.sh from the bus alone (candump -L of vcan0; node 1, default PDO mapping).

The detection latency is counted in SYNCs, the loop's ticks: from the SYNC whose answer shows the
fault (a TPDO1 with the fault bit, a TPDO1 with a wrong DLC, or no answer at all) to the first
RPDO1 whose controlword is no longer "enable operation" — 1 means the reaction went out in the
very tick that saw the fault. Then every RPDO1 after the reaction must carry zero torque.
Scenarios: drive_fault, silent, malformed (the fault is on the bus), controlled_stop (no fault:
the torque must ramp without a jump before the final disable voltage)."""
import sys

SYNC, TPDO1, RPDO1 = "080", "181", "201"
ENABLE_OPERATION, QUICK_STOP, DISABLE_VOLTAGE = 0x0F, 0x02, 0x00


def frames(path):
    for line in open(path):
        parts = line.split()
        if len(parts) == 3 and "#" in parts[2]:
            cob, data = parts[2].split("#", 1)
            yield cob, bytes.fromhex(data)


def u16(b, i): return b[i] | b[i + 1] << 8
def i16(b, i): return int.from_bytes(b[i:i + 2], "little", signed=True)


def main():
    scenario, log, bound = sys.argv[1], sys.argv[2], int(sys.argv[3])
    bus = list(frames(log))
    failures = []

    def check(ok, what):
        print(("ok     " if ok else "FAILED ") + what)
        if not ok:
            failures.append(what)

    # The first RPDO1 that is no longer "enable operation" after the drive was enabled.
    enabled = next((i for i, (c, d) in enumerate(bus) if c == RPDO1 and u16(d, 0) == ENABLE_OPERATION), None)
    check(enabled is not None, "the drive was enabled")
    if enabled is None:
        return 1
    reaction = next((i for i in range(enabled, len(bus)) if bus[i][0] == RPDO1 and u16(bus[i][1], 0) != ENABLE_OPERATION), None)
    check(reaction is not None, "a reaction (an RPDO1 that stops the drive) was sent")
    if reaction is None:
        return 1
    word = u16(bus[reaction][1], 0)
    print(f"       reaction: controlword 0x{word:02X} at frame {reaction}")

    if scenario != "controlled_stop":
        if scenario == "drive_fault":
            shows = lambda c, d: c == TPDO1 and len(d) == 8 and (u16(d, 0) & 0x4F) in (0x08, 0x0F)
        elif scenario == "malformed":
            shows = lambda c, d: c == TPDO1 and len(d) != 8
        else:  # silent: the first SYNC after the drive's last TPDO1
            last = max(i for i, (c, _) in enumerate(bus[:reaction]) if c == TPDO1)
            shows = lambda c, d, last=last: False
            first_unanswered = next(i for i in range(last, reaction) if bus[i][0] == SYNC)
        if scenario != "silent":
            seen = next((i for i in range(enabled, reaction) if shows(*bus[i])), None)
            check(seen is not None, f"the fault shows on the bus before the reaction ({scenario})")
            if seen is None:
                return 1
            fault_sync = max(i for i in range(seen) if bus[i][0] == SYNC)
        else:
            fault_sync = first_unanswered
        ticks = sum(1 for c, _ in bus[fault_sync:reaction] if c == SYNC)
        check(ticks <= bound, f"detected and reacted to within {ticks} tick(s) (bound {bound})")
        check(word in (QUICK_STOP, DISABLE_VOLTAGE), f"the reaction is quick stop or disable (0x{word:02X})")
    else:
        torques = [i16(d, 2) for c, d in bus[enabled:reaction] if c == RPDO1]
        steps = [abs(b - a) for a, b in zip(torques, torques[1:])]
        check(word == DISABLE_VOLTAGE, f"the controlled stop ends with disable voltage (0x{word:02X})")
        check(max(steps) <= 30, f"no torque jump up to the disable: largest step {max(steps)} per mille (≤ 30)")
        check(max(abs(t) for t in torques[-10:]) > 0, "the stop came mid-motion: torque was applied up to it")

    after = [i16(d, 2) for c, d in bus[reaction:] if c == RPDO1]
    check(all(t == 0 for t in after), f"zero torque in all {len(after)} RPDO1 frames from the reaction on")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
