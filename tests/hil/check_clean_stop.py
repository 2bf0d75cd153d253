#!/usr/bin/python3
"""check_clean_stop.py CANDUMP_LOG [IFACE...]: a normal stop leaves no EMCY on the drives. After
the stop (the last RPDO1 or RPDO2 whose controlword is "enable operation", 0x0F) no EMCY
(0x081..0x0FF) but the error reset (code 0x0000) may appear on the bus. The caller keeps the bus log
running for a second past jointd's exit: a drive's 0x1016 consumer left armed times out 300 ms
after jointd's last heartbeat (EMCY 0x8130). Without IFACE, every interface in the log."""
import sys

ENABLE_OPERATION = 0x0F


def main():
    log, wanted = sys.argv[1], sys.argv[2:]
    buses = {}
    for line in open(log):
        parts = line.split()
        if len(parts) == 3 and "#" in parts[2]:
            cob, data = parts[2].split("#", 1)
            buses.setdefault(parts[1], []).append((float(parts[0].strip("()")), int(cob, 16), data))
    failures = 0
    for iface in wanted or sorted(buses):
        frames = buses.get(iface, [])
        enabled = [i for i, (_, cob, data) in enumerate(frames)
                   if ((cob & 0x780 == 0x200 and len(data) >= 8) or (cob & 0x780 == 0x300 and len(data) >= 4))
                   and int(data[2:4] + data[0:2], 16) == ENABLE_OPERATION]
        if not enabled:
            print(f"FAILED {iface}: the drive was never enabled")
            failures += 1
            continue
        after = frames[enabled[-1] + 1:]
        emcys = [f"{cob:03X}#{data}" for _, cob, data in after
                 if 0x081 <= cob <= 0x0FF and data[:4] != "0000"]
        ok = not emcys
        failures += 0 if ok else 1
        print(f"{'ok    ' if ok else 'FAILED'} {iface}: {len(emcys)} EMCY after the stop "
              f"({', '.join(emcys[:5]) or 'none'}; error resets allowed)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
