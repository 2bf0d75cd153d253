# jointd-simdrive as a real CiA 402 drive comes out of its box (hal/simdrive/drive_profile.hpp,
# DriveProfile::as_shipped()): a master must set it up by SDO before it runs:
#
#   jointd-simdrive --config config/simdrive-as-shipped.yaml --interface vcan0
#
# `profile: as_shipped` alone gives all of the values below; they are spelled out so that a test
# can see, and change, each. Keys as in config/simdrive.yaml.
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.1
heartbeat_ms: 100
plant_substeps: 10

profile: as_shipped
behaviour:
  device_type: 0x00020192
  vendor_id: 0x0000ABCD                 # made up: no real vendor is imitated
  product_code: 0x00020001
  revision: 0x00010000
  device_name: jointd-simdrive
  sdo_size_indicated: false             # expedited answers 0x42
  velocity_unit: 0xFDB44700             # 0x606C in 0.001 rpm
  max_torque_permille: 3000             # 0x6072: 300 % of 0x6076
  rated_torque_written_by_master: true  # 0x6076 = 0 until written
  supported_drive_modes: 0x00000200
  mode_switch_delay_s: 0.5              # 0x6061 reads -1 for 0.5 s after 0x6060 is written
  pending_mode_display: minus_one
  follow_bit: needs_timing              # bit 12 and torque only once 0x1006 and 0x60C2 match
  sync_watchdog: false                  # the drive does not watch the SYNC
  quick_stop_option: 2
  abort_connection_option: 1            # a 0x1016 timeout is a fault
  slow_down_deceleration_rad_s2: 50.0
  quick_stop_deceleration_rad_s2: 200.0
  brake_gain_nm_s_rad: 200.0
  heartbeat_consumers: []               # the master writes 0x1016
  boot_warnings: [0x8110]               # CAN overrun at boot, error register 0x11, never reset
  # A common factory mapping: the controlword alone in; statusword + position and velocity +
  # torque out, on change (255) with a 100 ms event timer, TPDO2 at most every 1 ms.
  rpdos:
    - {cob_id: 0, valid: true, transmission_type: 255, inhibit_100us: 0, event_timer_ms: 0,
       objects: [0x60400010]}
  tpdos:
    - {cob_id: 0, valid: true, transmission_type: 255, inhibit_100us: 0, event_timer_ms: 100,
       objects: [0x60410010, 0x60640020]}
    - {cob_id: 0, valid: true, transmission_type: 255, inhibit_100us: 10, event_timer_ms: 100,
       objects: [0x606C0020, 0x60770010]}

nodes:
  - node_id: 1
    rated_torque_mnm: 10000             # the motor's: what the master should write to 0x6076
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}

faults: []
