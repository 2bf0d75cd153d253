# jointd-simdrive: simulated CiA 402 drives (cyclic synchronous torque) with the paper's pendulum
# as the load, answering on a CAN interface:
#
#   jointd-simdrive --config config/simdrive.yaml --interface vcan0
#
# Every key is optional; the values below are the defaults, except `faults` (default: none).
# Unknown keys are rejected. Behaviour in detail: hal/simdrive/sim_drive.hpp. A drive as real
# drives come out of their box: config/simdrive-as-shipped.yaml.

# lockstep: every SYNC advances the plant by exactly period_s, whatever the wall clock, so a run
#           is deterministic (use this in the vcan guest, whose timers jitter by milliseconds);
# realtime: every SYNC advances the plant by the time measured since the previous SYNC.
mode: lockstep
period_s: 0.001        # the master's SYNC period (s), in (0, 1]
# No SYNC for this long while operation is enabled: quick stop and EMCY 0x8100 (only with
# behaviour.sync_watchdog). Also the longest a transitional state (quick stop active, fault
# reaction active) lasts without SYNC. In (period_s, 60].
sync_timeout_s: 0.1
heartbeat_ms: 100      # default of 0x1017 (ms, 0 = no heartbeat), 0..65535
plant_substeps: 10     # RK4 steps per period, 1..1000

# friendly:   the drive jointd's first tests were written against (docs/design.md's default
#             mapping on every SYNC, velocity in increments/s, the mode active at once, ...);
# as_shipped: a drive out of its box (see config/simdrive-as-shipped.yaml for its values).
# `behaviour` below starts from the profile's values; each key given overrides one.
profile: friendly

# How the drive behaves where real drives differ (hal/simdrive/drive_profile.hpp). The values
# below are the friendly profile's; they apply to every node.
behaviour:
  # Identity. 0x1000 device type (low 16 bits: the profile, 402; anything else presents a device
  # that is no drive), 0x1018:01..03, 0x1008 (1..64 characters; > 4 is a segmented upload).
  device_type: 0x00020192
  vendor_id: 0x00000000
  product_code: 0x00000402
  revision: 0x00010000
  device_name: jointd-simdrive
  # true: expedited upload answers 0x43/0x47/0x4B/0x4F; false: 0x42 (size not indicated).
  sdo_size_indicated: true
  # 0x60A9 SI unit velocity of 0x606C: 0 = increments/s and no object 0x60A9; else a code
  # 0xEEB4TT00 (EE power of ten -9..9, B4 revolution, TT 0x47 minute or 0x03 second), e.g.
  # 0x00B44700 = 1 rpm, 0xFDB44700 = 0.001 rpm.
  velocity_unit: 0
  max_torque_permille: 32767            # default of 0x6072 (‰ of 0x6076), 0..65535
  # true: 0x6076 reads 0 after reset node until the master writes it (it is then read-write).
  rated_torque_written_by_master: false
  supported_drive_modes: 0x00000200     # 0x6502; bit 9 (CST) needed; modes 1..10 = bits 0..9
  # 0x6061 follows a write of 0x6060 this long after it (s, 0..60); meanwhile it reads the
  # previous mode or -1 (pending_mode_display: previous | minus_one), and enabling operation
  # is refused (switched on, warning bit 7).
  mode_switch_delay_s: 0.0
  pending_mode_display: previous
  # Statusword bit 12 in CST: never (target torque applied in operation enabled), always (set in
  # operation enabled), needs_timing (set once 0x1006 and 0x60C2 were written to the SYNC
  # period; until then target torque is ignored, torque 0).
  follow_bit: always
  sync_watchdog: true                   # see sync_timeout_s
  quick_stop_option: 2                  # default of 0x605A: 0, 1, 2, 5, 6
  abort_connection_option: 1            # default of 0x6007: 0 none, 1 fault, 2 disable voltage,
                                        # 3 quick stop (on a 0x1016 heartbeat timeout)
  # The ramps of quick stop options 1/5 (slow-down) and 2/6 (quick stop), rad/s² of the motor,
  # ≥ 0; 0 = no ramp (torque off at once, switch on disabled at the next SYNC). A ramp brakes
  # along v(t) with a velocity loop, torque = brake_gain_nm_s_rad · (v_ramp − v) within 0x6072.
  slow_down_deceleration_rad_s2: 0.0
  quick_stop_deceleration_rad_s2: 0.0
  brake_gain_nm_s_rad: 200.0            # > 0
  # 0x60C2:02 (the interpolation period's exponent): writable | read_only (abort 0x06010002, it
  # stays -3) | only_minus_3 (any other exponent aborted with 0x06090030, as Nanotec drives).
  # 0x6076 is read-only unless rated_torque_written_by_master.
  interpolation_exponent: writable
  # A real bus's imperfections (docs/hil.md), all off here:
  skip_sync_every_n: 0                  # the synchronous TPDOs of every n-th SYNC after NMT start
                                        # are not sent (0 none, else 2..1000000) ...
  skip_sync_probability: 0.0            # ... and of any SYNC with this probability, in [0, 1)
  duplicate_tpdo_every_n: 0             # TPDO1 of every n-th SYNC sent twice (0: never)
  pad_tpdos: false                      # every TPDO with DLC 8 (zeros after the mapped bytes)
  event_tpdos_on_start: true            # false: event-driven TPDOs only on a change (and their
                                        # event timer), never on entering operational
  heartbeat_on_state_change: true       # false: the heartbeat only on its period
  # CANopenNode's SYNC consumer: from the first SYNC in pre-operational or operational on, no
  # SYNC for sync_watchdog_factor x 0x1006 (when 0x1006 != 0) -> EMCY 0x8100, then
  # sync_error_behaviour (0x1029:01): pre_operational (CANopenNode's Linux reference device) or
  # fault (a drive fault 0x8100). The next SYNC clears the error (EMCY 0x0000).
  strict_sync_watchdog: false
  sync_watchdog_factor: 1.5             # 1..100
  sync_error_behaviour: pre_operational
  ignore_syncs_after_start_s: 0.0       # SYNCs this long after NMT start are ignored, 0..10 s
  sdo_answer_delay_s: 0.0               # every SDO answer this long after its request, 0..10 s
  # The synchronous TPDOs (sampled at the SYNC) go out min..max s after it, uniform per SYNC
  # (max 0: a fixed delay of min), each in 0..1 s: a drive that answers at its next internal cycle.
  sync_answer_delay_min_s: 0.0
  sync_answer_delay_max_s: 0.0
  random_seed: 1                        # of skip_sync_probability and the answer delay, 0..2^32-1
  # Defaults of 0x1016:01..04, at most 4: [{node_id: 127, time_ms: 300}, ...]. none: [].
  heartbeat_consumers: []
  # EMCY codes sent after every boot-up (reset node, power on), e.g. [0x8110] (CAN overrun):
  # warnings, never reset; they stay in 0x1001, 0x1003 and statusword bit 7. At most 4.
  boot_warnings: []
  # The stored PDOs (what reset communication restores), RPDO1..4 / TPDO1..4 in order; those
  # not listed are not valid and empty. cob_id 0 = predefined (RPDO k: 0x100·k + 0x100 + n,
  # TPDO k: 0x100·k + 0x80 + n); transmission_type 0..240 (SYNC) or 254/255 (event);
  # inhibit_100us and event_timer_ms 0..65535; objects: index << 16 | sub << 8 | bits, the
  # mappable objects of hal/simdrive/object_dictionary.hpp, at most 64 bits.
  rpdos:
    - {cob_id: 0, valid: true, transmission_type: 1, inhibit_100us: 0, event_timer_ms: 0,
       objects: [0x60400010, 0x60710010]}
  tpdos:
    - {cob_id: 0, valid: true, transmission_type: 1, inhibit_100us: 0, event_timer_ms: 0,
       objects: [0x60410010, 0x60640020, 0x60770010]}
    - {cob_id: 0, valid: true, transmission_type: 1, inhibit_100us: 0, event_timer_ms: 0,
       objects: [0x606C0020, 0x60610008]}

# One coupled arm as the load of every node instead of a pendulum each (lockstep mode only;
# hal/simdrive/arm_plant.hpp): the URDF's chain from base_link to tip_link (relative to this
# file), gravity in the base frame. The keys, their errors and the relative paths are jointd's
# `arm:` (docs/config.md, "Arm model"; one reader, src/config/arm_config.hpp): plant_urdf, where
# given, is the arm this drive simulates; controller_model: pendulums (jointsim's) is refused.
# Each node then names the joint it drives (joint:, every
# driven joint exactly once) and has no plant:. The first SYNC of each cycle on any interface
# steps the whole arm with every joint's torque (zero while a drive is not in operation enabled).
# arm: {urdf: arm.urdf, base_link: base_link, tip_link: tool0, gravity_m_s2: [0, 0, -9.81]}

nodes:
  - node_id: 1                          # 1..127, distinct per interface
    # interface: vcan1                  # the CAN interface it answers on (default: --interface);
    #                                   #   one thread per interface, one process for all of them
    # joint: shoulder_pan               # with arm: the URDF joint this node drives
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
# --inject '{kind: ..., ...}' with the same keys. node_id may be left out with one node;
# interface: NAME says which node is meant when its node-ID is on several interfaces.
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
#        no_answer                 no synchronous TPDO at all (count consecutive misses)
#   {kind: drop_boot_up, count: N}                    the first N boot-ups are not sent
#                                                     (count left out: none ever is)
#   {kind: sdo_abort, index: 0x6076, sub_index: 0, abort_code: 0x08000000}
#                                                     every request for that object is aborted
#   {kind: refuse_fault_reset}                        fault reset (and reset node) never clear a
#                                                     fault
#   {kind: refuse_mapping, index: 0x6077, sub_index: 0, abort_code: 0x06040041}
#                                                     writing that object as a mapping entry is
#                                                     aborted (default code 0x06040041)
#   {kind: mode_never_reached}                        0x6061 never follows 0x6060 (so operation
#                                                     is never enabled)
#   {kind: reboot, at_s: T}                           the drive reboots: boot-up frame, then
#                                                     pre-operational with the stored mapping
#   {kind: warning, at_s: T, error_code: 0x4310}      an EMCY with the code (default 0x4310, drive
#                                                     temperature), then statusword bit 7 and the
#                                                     code's error register bits until reset node;
#                                                     the power state stays
#   {kind: late_answer, at_s: T, delay_s: D}          the synchronous TPDOs of the SYNC at T go out
#                                                     D s after it (0 < D ≤ 1): one late answer
faults: []
