"""Judges a jointd run over a flooded vcan (flood_over_vcan.sh): the outcome, the drive's final
state and the counters of bad input on both sides.

check_flood_run.py JOINTD_EXIT_STATUS RESULT_DIR BOUND_RAD
"""
import json
import os
import re
import sys

status = int(sys.argv[1])
results = sys.argv[2]
bound = float(sys.argv[3])
log = open(os.path.join(results, "jointd.log")).read()
drive_log = open(os.path.join(results, "simdrive.log")).read()
failures = 0


def check(ok, what):
    global failures
    print(("ok     " if ok else "FAILED ") + what)
    failures += 0 if ok else 1


sent = re.search(r"socket: \d+ frames sent, \d+ dropped \(tx queue full\), (\d+) received", drive_log)
print(f"the drive received {sent.group(1) if sent else '?'} frames (its filter: NMT, SYNC, RPDO1 and SDO requests of node 1)")
ignored = re.search(r"node 1: ignored \d+ RPDO1 .*", drive_log)
print("the drive " + (ignored.group(0)[len("node 1: "):] if ignored else "logged no counts"))

check(status < 128, f"jointd was not killed by a signal (exit {status})")
for bad in ("terminate called", "Sanitizer", "runtime error", "Segmentation"):
    check(bad not in log, f"no '{bad}' in jointd's log")
if status == 0:
    summary = json.load(open(os.path.join(results, "summary.json")))
    offline = json.load(open(os.path.join(results, "offline.json")))["runs"][0]
    check(summary["end"] == "completed", f"jointd completed the trajectory (end: {summary['end']})")
    print(f"       {summary['io_problem_ticks']} tick(s) with an I/O problem (late feedback, bus error)")
    for hil, off in zip(summary["joints"], offline["joints"]):
        for key in ("e_max_rad", "rmse_rad"):
            diff = abs(hil[key] - off[key])
            check(diff <= bound, f"{hil['name']} {key}: flooded vcan {hil[key]:.6e}, offline {off[key]:.6e}, "
                                 f"|difference| {diff:.2e} <= {bound:.1e} rad")
else:
    stop = re.search(r"'[^']+' ends the loop|overrun policy tripped|failed: .*", log)
    check(status in (1, 4, 5) and stop is not None,
          f"jointd stopped with a clear fault: exit {status}, '{stop.group(0) if stop else 'no message'}'")

counted = re.search(r"drives stopped: .*bad input ignored: node 1: (\d+) malformed, (\d+) unexpected", log)
check(counted is not None and int(counted.group(1)) > 0,
      "the master counted the flood: " + (counted.group(0).split("bad input ignored: ")[1] if counted else "nothing"))
final = re.search(r"node 1: at exit (.*), NMT (.*), applied torque (-?\d+) permille", drive_log)
check(final is not None and final.group(3) == "0" and final.group(1) != "operation enabled",
      "the drive ends without torque: " + (final.group(0) if final else "no final state in its log"))
sys.exit(1 if failures else 0)
