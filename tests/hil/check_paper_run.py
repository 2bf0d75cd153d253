"""Checks a jointd run over vcan against the offline simulator (every joint) and the sequence of
each bus in its bus log.

check_paper_run.py SUMMARY_JSON OFFLINE_JSON CANDUMP_LOG BOUND_RAD [--lossy] [--no-duplicates]

BOUND_RAD: one bound for every joint, or one per joint in the config's order, comma-separated
(the arm's, derived joint by joint in docs/hil.md, "The arm's bound").

--lossy: the drive skips answers on purpose (jointd-simdrive's skip_sync_*): ticks with a problem
are allowed up to the missed answers jointd's summary counts (bus.missed_syncs), which are printed.
--no-duplicates: the drive sends no TPDO twice, so jointd's summary counts a duplicate only where
time cannot tell an answer from the next SYNC's (docs/design.md): a drive answer that came after
the next SYNC (the guest's stalls) shifts its two TPDOs once, with a miss or a late answer beside
it. So: bus.duplicate_tpdos <= 2 x (missed_syncs + late_answers); 0 when nothing was missed. The
SYNC keeper's SYNCs and the stop's cycles add none (they added ~40 before).
"""
import json
import sys

summary = json.load(open(sys.argv[1]))
offline = json.load(open(sys.argv[2]))["runs"][0]
bus_log = sys.argv[3]
bounds = [float(b) for b in sys.argv[4].split(",")]
lossy = "--lossy" in sys.argv[5:]
no_duplicates = "--no-duplicates" in sys.argv[5:]
failures = 0


def check(ok, what):
    global failures
    print(("ok     " if ok else "FAILED ") + what)
    failures += 0 if ok else 1


check(summary["end"] == "completed", f"jointd completed the trajectory (end: {summary['end']})")
check(summary["cycles"] == offline["samples"], f"{summary['cycles']} ticks, as offline ({offline['samples']})")
if lossy:
    bus = summary.get("bus") or {}
    missed = bus.get("missed_syncs", 0)
    check(missed > 0, f"jointd counted the drive's skipped answers: bus {bus}")
    check(summary["io_problem_ticks"] <= missed,
          f"ticks with a problem ({summary['io_problem_ticks']}) no more than missed answers ({missed})")
else:
    check(summary["io_problem_ticks"] == 0, f"no tick with late feedback or a drive fault ({summary['io_problem_ticks']})")
if no_duplicates:
    bus = summary.get("bus") or {}
    explained = 2 * (bus.get("missed_syncs", 0) + bus.get("late_answers", 0))
    check(bus.get("duplicate_tpdos", 0) <= explained,
          f"duplicate TPDOs counted ({bus.get('duplicate_tpdos')}) only beside misses or late answers (at most "
          f"{explained}), none sent twice: bus {bus}")
check(len(summary["joints"]) == len(offline["joints"]),
      f"{len(summary['joints'])} joints, as offline ({len(offline['joints'])})")
# The summary's drives (daemon/drive_report.hpp): one per joint, the master's counts of it.
drives = summary.get("drives") or []
check(len(drives) == len(summary["joints"]) and all(d["node"] >= 1 and d["latency_ms"]["enabling_max"] > 0 for d in drives),
      f"the summary has each joint's drive with its measured latency ({len(drives)} drive(s))")
if drives:
    check(sum(d["counters"]["missed_answers"] for d in drives) == (summary.get("bus") or {}).get("missed_syncs", 0),
          "the drives' missed answers add up to the bus's")
check(len(bounds) in (1, len(summary["joints"])),
      f"{len(bounds)} bound(s) for {len(summary['joints'])} joints: one, or one per joint")
if len(bounds) not in (1, len(summary["joints"])):
    sys.exit(1)
for index, (joint_hil, joint_off) in enumerate(zip(summary["joints"], offline["joints"])):
    bound = bounds[index if len(bounds) > 1 else 0]
    for key in ("e_max_rad", "rmse_rad"):
        diff = abs(joint_hil[key] - joint_off[key])
        check(diff <= bound, f"{joint_hil['name']} {key}: vcan {joint_hil[key]:.6e}, offline {joint_off[key]:.6e}, "
                             f"|difference| {diff:.2e} <= {bound:.2e} rad")

# The first appearance of each kind of frame, in bus order, on each bus of the log (candump -L
# names each frame's interface).
first = {}
kinds = {0x000: "NMT", 0x080: "SYNC"}
for index, line in enumerate(open(bus_log)):
    _, iface, frame = line.split()
    cob = int(frame.split("#")[0], 16)
    kind = kinds.get(cob) or {0x180: "TPDO1", 0x200: "RPDO1", 0x280: "TPDO2", 0x600: "SDO", 0x580: "SDO"}.get(cob & 0x780)
    if kind and kind not in first.setdefault(iface, {}):
        first[iface][kind] = index
check(len(first) > 0, f"the bus log has frames ({', '.join(sorted(first)) or 'none'})")
for iface, on_bus in sorted(first.items()):
    order = sorted(on_bus, key=on_bus.get)
    # The master's safe start (controlword and target torque 0 by SDO) may come before its NMT reset;
    # the cyclic frames only after NMT and the SDO set-up.
    cyclic = [k for k in order if k not in ("NMT", "SDO")]
    # An event-driven TPDO2 (the compact mapping's statusword, sent on a change) may come after RPDO1.
    check(order[:2] in (["NMT", "SDO"], ["SDO", "NMT"])
          and cyclic in (["SYNC", "TPDO1", "TPDO2", "RPDO1"], ["SYNC", "RPDO1", "TPDO1", "TPDO2"],
                         ["SYNC", "TPDO1", "RPDO1", "TPDO2"]),
          f"{iface}: bus log order of first frames: " + ", ".join(order))
sys.exit(1 if failures else 0)
