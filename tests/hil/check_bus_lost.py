#!/usr/bin/python3
"""check_bus_lost.py CANDUMP_LOG LOST_IFACE BOUND_TICKS: judges a run of bus_lost_over_vcan.sh
from the bus alone (candump -L of every bus; the default PDO mapping on every node).

One bus (LOST_IFACE) loses a drive mid-move: the fault tick is that bus's first SYNC, once the
move is under way there, that one of its drives leaves without a TPDO1 before the next SYNC. Every
drive on every bus must then be stopped: its first RPDO1 whose controlword is no longer "enable
operation" (the reaction) must go out within BOUND_TICKS ticks, counted as in check_fault_run.py
in SYNCs of LOST_IFACE from the fault tick's on (1: in the very tick that saw it). The buses are
put side by side by candump's receive time stamps; each tick sends the SYNC on every bus before
any RPDO, so a reaction of tick k on another bus lies between LOST_IFACE's SYNCs k and k + 1.
The reaction must be quick stop or disable voltage, the drive must have had torque up to it (the
loss came mid-move), and every RPDO1 from it on must carry zero torque."""
import sys

ENABLE_OPERATION, QUICK_STOP, DISABLE_VOLTAGE = 0x0F, 0x02, 0x00


def frames(path):
    """(time_s, iface, cob_id, data) of each frame in the log, in log order."""
    for line in open(path):
        parts = line.split()
        if len(parts) == 3 and "#" in parts[2]:
            cob, data = parts[2].split("#", 1)
            yield float(parts[0].strip("()")), parts[1], int(cob, 16), bytes.fromhex(data)


def u16(b, i): return b[i] | b[i + 1] << 8
def i16(b, i): return int.from_bytes(b[i:i + 2], "little", signed=True)


def main():
    log, lost_iface, bound = sys.argv[1], sys.argv[2], int(sys.argv[3])
    bus = list(frames(log))
    failures = []

    def check(ok, what):
        print(("ok     " if ok else "FAILED ") + what)
        if not ok:
            failures.append(what)

    # Every drive on every bus: the RPDO1s (0x200 + n) the master sent it.
    rpdo1 = {}
    for t, iface, cob, data in bus:
        if 0x201 <= cob <= 0x27F and len(data) == 4:
            rpdo1.setdefault((iface, cob - 0x200), []).append((t, u16(data, 0), i16(data, 2)))
    check(len({iface for iface, _ in rpdo1}) >= 2 and lost_iface in {iface for iface, _ in rpdo1},
          "drives on two buses or more, " + lost_iface + " among them: " +
          ", ".join(f"{iface} node {node}" for iface, node in sorted(rpdo1)))
    enabled_at = {}
    for key, sent in rpdo1.items():
        enabled_at[key] = next((t for t, word, _ in sent if word == ENABLE_OPERATION), None)
    check(all(t is not None for t in enabled_at.values()), "every drive was enabled")
    if failures:
        return 1

    # The fault tick: the first SYNC of LOST_IFACE, once the move is under way there (its first
    # RPDO1 with torque: from then on each tick waits for every TPDO; while enabling, the master
    # does not), that one of its drives does not answer with a TPDO1 before the next SYNC.
    lost_nodes = sorted(node for iface, node in rpdo1 if iface == lost_iface)
    moving = [t for node in lost_nodes for t, _, torque in rpdo1[(lost_iface, node)] if torque != 0]
    check(len(moving) > 0, f"the move got under way on {lost_iface} (an RPDO1 with torque)")
    if not moving:
        return 1
    all_enabled = min(moving)
    syncs = [t for t, iface, cob, _ in bus if iface == lost_iface and cob == 0x080]
    answered = {}
    for t, iface, cob, data in bus:
        if iface == lost_iface and 0x181 <= cob <= 0x1FF and len(data) == 8:
            answered.setdefault(cob - 0x180, []).append(t)
    fault_sync = None
    for k, t in enumerate(syncs[:-1]):
        if t <= all_enabled:
            continue
        silent = [n for n in lost_nodes if not any(t < a < syncs[k + 1] for a in answered.get(n, []))]
        if silent:
            fault_sync = k
            print(f"       fault tick: {lost_iface} SYNC {k} unanswered by node(s) {silent}")
            break
    check(fault_sync is not None, f"a drive on {lost_iface} stopped answering mid-run")
    if fault_sync is None:
        return 1
    fault_time = syncs[fault_sync]

    for (iface, node), sent in sorted(rpdo1.items()):
        name = f"{iface} node {node}"
        at = next((i for i, (t, word, _) in enumerate(sent) if t > enabled_at[(iface, node)] and word != ENABLE_OPERATION),
                  None)
        check(at is not None, f"{name}: a reaction (an RPDO1 that stops the drive) was sent")
        if at is None:
            continue
        t_reaction, word, _ = sent[at]
        ticks = sum(1 for t in syncs if fault_time <= t <= t_reaction)
        check(1 <= ticks <= bound, f"{name}: reaction 0x{word:02X} within {ticks} tick(s) of the fault (bound {bound})")
        check(word in (QUICK_STOP, DISABLE_VOLTAGE), f"{name}: the reaction is quick stop or disable (0x{word:02X})")
        check(any(torque != 0 for _, _, torque in sent[max(0, at - 10):at]),
              f"{name}: torque was applied up to the reaction (mid-move)")
        after = [torque for _, _, torque in sent[at:]]
        check(all(torque == 0 for torque in after), f"{name}: zero torque in all {len(after)} RPDO1 frames from the reaction on")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
