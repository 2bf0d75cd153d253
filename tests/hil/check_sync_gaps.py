#!/usr/bin/python3
"""check_sync_gaps.py CANDUMP_LOG PERIOD_S ALLOWANCE_S [IFACE...]: the largest gap between two
SYNCs (0x080) on each interface of a candump -L log, from the first NMT start (000#01) to the
last SYNC, printed, and asserted <= 2 periods + ALLOWANCE_S when ALLOWANCE_S is a number; with
ALLOWANCE_S "report" only printed (the user-mode-linux guest stalls for up to seconds under load,
so a bound there tells nothing about jointd: the unit test Lifecycle.SyncHasNoHole... proves the
schedule, and a bound is for a host with vcan).

Printed per interface: the largest gap overall and where it was (seconds after NMT start, the
SYNC's index), and the largest in the hand-over (NMT start up to the 10th RPDO1 with operation
enabled, the first real-time ticks), the part docs/design.md promises to keep free of holes.
Without IFACE, every interface in the log."""
import sys

ENABLE_OPERATION = 0x0F


def main():
    log, period = sys.argv[1], float(sys.argv[2])
    allowance = None if sys.argv[3] == "report" else float(sys.argv[3])
    wanted = sys.argv[4:]
    buses = {}
    for line in open(log):
        parts = line.split()
        if len(parts) != 3 or "#" not in parts[2]:
            continue
        stamp, iface, frame = float(parts[0].strip("()")), parts[1], parts[2]
        cob, data = frame.split("#", 1)
        buses.setdefault(iface, []).append((stamp, int(cob, 16), data))
    failures = 0
    limit = None if allowance is None else 2 * period + allowance
    for iface in wanted or sorted(buses):
        frames = buses.get(iface, [])
        start = next((t for t, cob, data in frames if cob == 0 and data[:2] == "01"), None)
        if start is None:
            print(f"FAILED {iface}: no NMT start in the bus log")
            failures += 1
            continue
        syncs = [t for t, cob, _ in frames if cob == 0x080 and t >= start]
        # The controlword leads RPDO1 in the default mapping (4 bytes) and RPDO2 in the compact one.
        enabled = [t for t, cob, data in frames
                   if ((cob & 0x780 == 0x200 and len(data) >= 8) or (cob & 0x780 == 0x300 and len(data) >= 4))
                   and int(data[2:4] + data[0:2], 16) == ENABLE_OPERATION]
        handover_end = enabled[9] if len(enabled) >= 10 else (syncs[-1] if syncs else start)
        if len(syncs) < 2:
            print(f"FAILED {iface}: fewer than two SYNCs after NMT start")
            failures += 1
            continue
        gaps = [(b - a, i + 1, a - start) for i, (a, b) in enumerate(zip(syncs, syncs[1:]))]
        worst = max(gaps)
        handover = max((g for g in gaps if g[2] + start < handover_end), default=(0.0, 0, 0.0))
        ok = limit is None or worst[0] <= limit
        failures += 0 if ok else 1
        bound = ("(reported, not asserted)" if limit is None else
                 f"<= {limit * 1e3:.2f} ms (2 periods + {allowance * 1e3:.0f} ms allowance)")
        print(f"{'ok    ' if ok else 'FAILED'} {iface}: largest SYNC gap {worst[0] * 1e3:.2f} ms "
              f"(before SYNC {worst[1]}, {worst[2]:.3f} s after NMT start) {bound}; in the hand-over up to the "
              f"10th enabled tick {handover[0] * 1e3:.2f} ms; {len(syncs)} SYNCs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
