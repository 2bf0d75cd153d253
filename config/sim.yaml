# jointd on the in-process simulated plant: the paper's combined controller (eq. 26) tracking its
# T = 1 s, 1 rad move at 1 kHz in real time. Run by:  jointd --config config/sim.yaml
# The same file runs offline with:                   jointsim --config config/sim.yaml
# Every key is documented in docs/config.md.

controller: combined           # feedback | feedforward | combined
control_period_s: 0.001        # 1 kHz
hold_s: 0.5                    # keep holding the final position this long after the trajectory
on_complete: controlled_stop   # then: hold (the default: until SIGTERM) | controlled_stop | quick_stop (docs/faults.md)

realtime:
  policy: enforce              # enforce: no SCHED_FIFO / memory lock is a start-up error; ignore: warn
  priority: 80                 # SCHED_FIFO priority of the loop thread (1..99)
  cpu_affinity: [1]            # CPUs the loop may run on

overrun:                       # a tick waking more than one period late is an overrun; a fault when
  max_consecutive: 3           #   this many happen in a row,
  window_ticks: 1000           #   or max_in_window of the last window_ticks ticks overran
  max_in_window: 50           # (10 on an arm, config/arm.yaml; our shared VMs wake 2–5 times a second > 1 ms late)

telemetry:
  csv_path: ../out/sim-telemetry.csv   # relative to this file: out/ of the repository; one row per joint per tick
  ring_capacity_samples: 8192       # RT thread → writer thread buffer (8 s at 1 kHz)

flight_recorder:               # after a fault, the telemetry around it in a file of its own
  directory: ../out/flight     # relative to this file; jointd-flight-<UTC>-tick<k>.csv; "" turns it off
  pre_fault_s: 5.0             # kept from before the fault
  post_fault_s: 0.5            # recorded after it

backend: sim                   # the in-process plant (lock-step: one control period per tick)
sim:
  delay_ticks: 0               # command delay of the simulated drive; 1 is what CANopen has
  plant_substeps: 2            # RK4 steps per control period (2 and 10 agree to 1e-15 rad here)

faults:                        # docs/faults.md: every fault, its detection bound and reaction
  controlled_stop_s: 0.5       # controlled stop: decelerate to rest over at least this, hold, then disable
  auto_retries: 0              # fault reset and resume from the measured position this many times
  reactions:                   # quick_stop | disable | controlled_stop (the defaults shown)
    stop_requested: controlled_stop
    following_error: controlled_stop

joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}   # the simulated arm
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}   # the controller's model
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits:                    # every key optional; absent: off (docs/config.md, docs/faults.md)
      max_torque_nm: 20.0      # saturation (counted in the summary, flagged in telemetry)
      max_torque_rate_nm_s: 10000.0
      min_position_rad: -0.5   # soft limits: outside is a fault
      max_position_rad: 1.5
      max_velocity_rad_s: 4.0
      max_following_error_rad: 0.2
    trajectory:
      initial_position_rad: 0.0
      filter_cutoff_hz: 30.0
      moves:
        - {target_rad: 1.0, duration_s: 1.0, start_delay_s: 0.5, dwell_s: 2.5}
