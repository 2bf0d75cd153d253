# jointd-simdrive: simulated CiA 402 drives (cyclic synchronous torque) with the paper's pendulum
# as the load, answering on a CAN interface:
#
#   jointd-simdrive --config config/simdrive.yaml --interface vcan0
#
# Every key is optional; the values below are the defaults, except `faults` (default: none).
# Unknown keys are rejected. Behaviour in detail: hal/simdrive/sim_drive.hpp.

# lockstep: every SYNC advances the plant by exactly period_s, whatever the wall clock, so a run
#           is deterministic (use this in the vcan guest, whose timers jitter by milliseconds);
# realtime: every SYNC advances the plant by the time measured since the previous SYNC.
mode: lockstep
period_s: 0.001        # the master's SYNC period (s), in (0, 1]
# No SYNC for this long while operation is enabled: quick stop (torque off) and EMCY 0x8100.
# Also the longest a transitional state (quick stop active, fault reaction active) lasts without
# SYNC. In (period_s, 60].
sync_timeout_s: 0.1
heartbeat_ms: 100      # default of 0x1017 (ms, 0 = no heartbeat), 0..65535
plant_substeps: 10     # RK4 steps per period, 1..1000

nodes:
  - node_id: 1                          # 1..127, distinct
    # Motor rated torque 0x6076 (mN·m): the unit of target / actual torque is 1 ‰ of it. 10 N·m
    # gives 0.01 N·m per ‰ and ±327.67 N·m in the i16 range: the paper's fast move (T = 0.5 s,
    # I = 1.2, peak about 30 N·m) uses 3000 ‰ with ample headroom for feedback, and 0.01 N·m is
    # far below the torque changes of a 1 kHz loop. 1 N·m would clip at 32.767 N·m, too close.
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576  # 2^20 (a 20-bit encoder), 1..2^30
    initial_position_rad: 0.0           # at rest here at power-on, in [-100, 100]
    plant:                              # I·θ̈ + b·θ̇ + mgl_e·sin θ = u; all three keys needed
      inertia_kgm2: 1.0                 # I > 0 (the paper's modelling error: 1.2)
      damping_nms: 1.0                  # b ≥ 0
      gravity_torque_nm: 1.0            # mgl_e ≥ 0

# Injected faults, for the master's safety tests; also given on the command line as
# --inject '{kind: ..., ...}' with the same keys. node_id may be left out with one node.
# Timed faults (at_s) count from the node's first NMT start: in lockstep mode at SYNC
# k = ceil(at_s / period_s) counting that NMT start's first SYNC as 0; in realtime mode at the
# wall time at_s after it. Each fires once.
#
#   {kind: drive_fault, at_s: T, error_code: 0x2310}  fault reaction → fault, EMCY with the code
#                                                     (default 0x2310, continuous over-current)
#   {kind: go_silent, at_s: T}                        from T on: ignores every frame, sends nothing
#   {kind: malformed_frame, at_s: T, frame: F, count: 1}   on `count` SYNCs from T, where F is
#        tpdo1_wrong_dlc           TPDO1 with 7 data bytes instead of 8
#        unsolicited_sdo_response  an SDO read response of 0x6041 besides the TPDOs
#        foreign_node_tpdo1        TPDO1 sent on the COB-ID of node (n % 127) + 1
#   {kind: drop_boot_up, count: N}                    the first N boot-ups are not sent
#                                                     (count left out: none ever is)
#   {kind: sdo_abort, index: 0x6076, sub_index: 0, abort_code: 0x08000000}
#                                                     every request for that object is aborted
#   {kind: refuse_fault_reset}                        fault reset (and reset node) never clear a
#                                                     fault
faults: []
