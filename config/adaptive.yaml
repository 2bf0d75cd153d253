# Beyond the paper: adaptation and learning under the paper's true 20 % inertia error, on a
# CANopen-like loop. Run by: jointsim --config config/adaptive.yaml [--format json]
#
# Every scenario: plant I = 1.2 kg·m², the controller's model I = 1.0, T = 0.5 s, 1 kHz, one tick
# of command delay (the torque of tick k acts over tick k + 1, as a CiA 402 drive applies an
# RPDO at the next SYNC), 4 s runs as in config/paper.yaml.
#   baseline   the paper's combined controller, nothing adapts
#   adaptive   the feedforward's parameters estimated online by recursive least squares with
#              instrumental variables (control/adaptive_feedforward.hpp), within bounds, nominal
#              on divergence
#   learning   iterative learning over repetitions of the move (control/iterative_learning.hpp);
#              the figures printed are the last repetition's
# See docs/beyond-the-paper.md for the results and docs/config.md for every key.

anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  heavy: &heavy {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
  move_T05: &move_T05
    initial_position_rad: 0.0
    filter_cutoff_hz: 30.0
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  joint: &joint {plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}

scenarios:
  - name: baseline
    title: "Baseline: the paper's combined controller, plant I = 1.2 (model 1.0), T = 0.5 s, delay 1 tick"
    controllers: [combined]
    delay_ticks: 1
    joints: [*joint]
  - name: adaptive
    title: "Adaptive feedforward (recursive IV least squares), plant I = 1.2 (model 1.0), T = 0.5 s, delay 1 tick"
    controllers: [combined]
    delay_ticks: 1
    adaptation:
      enabled: true
      forgetting_factor: 0.999
      window_ticks: 10
      initial_covariance: 10.0
      max_covariance_trace: 100.0
      lower_bounds: {inertia_kgm2: 0.5, damping_nms: 0.0, gravity_torque_nm: 0.0}
      upper_bounds: {inertia_kgm2: 2.0, damping_nms: 3.0, gravity_torque_nm: 3.0}
      max_prediction_error_nm: 1.0
      prediction_error_window_ticks: 100
    joints: [*joint]
  - name: learning
    title: "Iterative learning, plant I = 1.2 (model 1.0), T = 0.5 s, delay 1 tick"
    controllers: [combined]
    delay_ticks: 1
    learning:
      repetitions: 5
      learning_gain: 1.0
      q_filter_cutoff_hz: 50.0
      max_correction_nm: 10.0
    joints: [*joint]
  # For comparison, what the adaptive path's lead (the feedforward of the torque's acting period,
  # ticks k+1 and k+2) does alone: the same feedforward with the nominal model, frozen — the
  # estimator's gain is nil with P₀ = 1e-12.
  - name: lead-only
    title: "Lead without adaptation (nominal model frozen), plant I = 1.2 (model 1.0), T = 0.5 s, delay 1 tick"
    controllers: [combined]
    delay_ticks: 1
    adaptation:
      enabled: true
      initial_covariance: 1.0e-12
      lower_bounds: {inertia_kgm2: 0.5, damping_nms: 0.0, gravity_torque_nm: 0.0}
      upper_bounds: {inertia_kgm2: 2.0, damping_nms: 3.0, gravity_torque_nm: 3.0}
      max_prediction_error_nm: 1.0e6
    joints: [*joint]
