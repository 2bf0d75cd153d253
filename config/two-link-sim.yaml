# jointd on the in-process coupled plant: the two-link arm of config/two-link.urdf with the
# combined controller (the arm's RNE feedforward + PD), the move of config/two-link.yaml.
# Run by:  jointd --config config/two-link-sim.yaml [--summary-json PATH]
# Its summary's E_max per joint equals `jointsim --config config/two-link.yaml`'s combined run
# (to 1e-12; tests/daemon). Every key is documented in docs/config.md.

controller: combined
control_period_s: 0.001
on_complete: quick_stop        # the run ends with its 3001st sample, as jointsim's

realtime:
  policy: ignore               # runs without SCHED_FIFO too (the plant is lock-step)

overrun:
  max_consecutive: 3
  window_ticks: 1000
  max_in_window: 50

backend: sim
sim:
  delay_ticks: 1               # the drive's one tick, as jointsim's two-link scenario
  plant_substeps: 10

arm: {urdf: two-link.urdf, base_link: base_link, tip_link: tool}

joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory:
      initial_position_rad: 0.0
      filter_cutoff_hz: 30.0
      moves: [{target_rad: 1.0, duration_s: 1.0, start_delay_s: 0.0, dwell_s: 2.0}]
  - name: elbow
    gains: {kp_nm_per_rad: 50.0, kd_nms_per_rad: 10.0}
    trajectory:
      initial_position_rad: 0.0
      filter_cutoff_hz: 30.0
      moves: [{target_rad: 0.5, duration_s: 1.0, start_delay_s: 0.0, dwell_s: 2.0}]
