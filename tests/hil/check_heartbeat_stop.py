"""Measures, from a candump -L log and the drive's log, how long a drive took to react to the
master's heartbeat stopping (jointd SIGKILLed), and checks it against the consumer time.

check_heartbeat_stop.py CANDUMP_LOG SIMDRIVE_LOG CONSUMER_MS MARGIN_MS [MASTER_NODE_ID]

From the last heartbeat of the master (0x700 + MASTER_NODE_ID, default 127: 0x77F) to
  - node 1's EMCY 0x8130 (heartbeat lost, 0x081#3081...) on the bus, and
  - the drive's log line "operation enabled -> quick stop active" (its 0x6007 reaction),
each must lie within [CONSUMER_MS - 20, CONSUMER_MS + MARGIN_MS]: not earlier (then something
else stopped it), not later than the consumer time plus the guest's scheduling margin.
"""
import datetime
import re
import sys

bus_log, drive_log = sys.argv[1], sys.argv[2]
consumer_ms, margin_ms = float(sys.argv[3]), float(sys.argv[4])
master = int(sys.argv[5]) if len(sys.argv) > 5 else 127
heartbeat_cob = f"{0x700 + master:03X}"
failures = 0


def check(ok, what):
    global failures
    print(("ok     " if ok else "FAILED ") + what)
    failures += 0 if ok else 1


last_heartbeat = emcy = last_torque = None
for line in open(bus_log):
    stamp, _, frame = line.split()
    t = float(stamp.strip("()"))
    cob, data = frame.split("#", 1)
    if cob == heartbeat_cob and emcy is None:
        last_heartbeat = t
    elif cob == "081" and data.upper().startswith("3081") and emcy is None:
        emcy = t
    elif cob == "201" and emcy is None:
        last_torque = t

check(last_heartbeat is not None, f"master heartbeats on 0x{heartbeat_cob} before the stop")
check(emcy is not None, "EMCY 0x8130 (heartbeat lost) from node 1 on the bus")
if failures:
    sys.exit(1)

lo, hi = consumer_ms - 20.0, consumer_ms + margin_ms
emcy_ms = (emcy - last_heartbeat) * 1e3
check(lo <= emcy_ms <= hi,
      f"last heartbeat 0x{heartbeat_cob} -> EMCY 0x8130: {emcy_ms:.1f} ms (consumer time {consumer_ms:.0f} ms, "
      f"allowed {lo:.0f} .. {hi:.0f} ms)")
if last_torque is not None:
    print(f"       (jointd's last RPDO1 {(emcy - last_torque) * 1e3:.1f} ms before the EMCY)")

# The drive's log: "[2026-12-17 19:11:22.521] [simdrive] [info] node 1: operation enabled -> quick stop active"
stop = None
for line in open(drive_log):
    if "node 1: operation enabled -> quick stop active" in line:
        m = re.match(r"\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\]", line)
        if m:
            stop = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").replace(
                tzinfo=datetime.timezone.utc).timestamp()
        break
check(stop is not None, "the drive's log shows its 0x6007 reaction: operation enabled -> quick stop active")
if stop is not None:
    # The drive logs local time with millisecond resolution: 1 ms more either way.
    stop_ms = (stop - last_heartbeat) * 1e3
    check(lo - 1 <= stop_ms <= hi + 1,
          f"last heartbeat 0x{heartbeat_cob} -> the drive leaves operation enabled: {stop_ms:.0f} ms (drive log)")
sys.exit(1 if failures else 0)
