# jointd on the in-process simulated plant with adaptive feedforward: config/adaptive.yaml's
# `adaptive` scenario as a daemon config — the plant's I = 1.2 kg·m² against the controller's
# model 1.0 (the paper's modelling error), the paper's move with T = 0.5 s, one tick of command
# delay (what a CiA 402 drive has), the feedforward's parameters estimated online
# (control/adaptive_feedforward.hpp). Run by:  jointd --config config/sim-adaptive.yaml
# The same file runs offline with:             jointsim --config config/sim-adaptive.yaml
# and both give config/adaptive.yaml's adaptive figures (tests/daemon/jointd_process_test.cpp).
# Every key is documented in docs/config.md.

controller: combined
control_period_s: 0.001        # 1 kHz
hold_s: 0.0                    # the move's dwell is the run, as in config/adaptive.yaml
on_complete: controlled_stop   # then hold at rest briefly and disable (docs/faults.md)

realtime:
  policy: none                 # an ordinary thread: runs anywhere (enforce on an arm, config/arm.yaml)

overrun: {max_consecutive: 0, max_in_window: 0}   # lock-step plant: the figures do not depend on timing

telemetry:
  csv_path: ../out/sim-adaptive-telemetry.csv   # relative to this file

flight_recorder:               # after a fault, the telemetry around it in a file of its own
  directory: ../out/flight     # relative to this file: out/flight of the repository

faults:
  controlled_stop_s: 0.5       # the end's stop (not tracked: the figures are the move's)

backend: sim
sim:
  delay_ticks: 1               # the torque of tick k acts over tick k + 1
  plant_substeps: 10           # as jointsim's scenarios

adaptation:                    # the keys and values of config/adaptive.yaml's adaptive scenario
  enabled: true
  forgetting_factor: 0.999
  window_ticks: 10
  initial_covariance: 10.0
  max_covariance_trace: 100.0
  lower_bounds: {inertia_kgm2: 0.5, damping_nms: 0.0, gravity_torque_nm: 0.0}
  upper_bounds: {inertia_kgm2: 2.0, damping_nms: 3.0, gravity_torque_nm: 3.0}
  max_prediction_error_nm: 1.0
  prediction_error_window_ticks: 100

joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}   # the simulated arm
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}   # the controller's model
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory:
      initial_position_rad: 0.0
      filter_cutoff_hz: 30.0
      moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
