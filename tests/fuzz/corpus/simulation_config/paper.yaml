# The paper's experiment (Kongthon, Tables I–IV), run by: jointsim --config config/paper.yaml
#
# Every scenario runs once per listed controller (feedback, feedforward, combined). "plant" is
# the simulated arm, "model" the controller's belief about it (used by the feedforward): the
# paper's modelling error is a plant with I = 1.2 kg·m² while the model keeps 1.0.
# Each trajectory is the paper's move: rest for t1 = T/2 (start_delay_s, default duration_s/2),
# one sine period of acceleration lasting T (duration_s) to 1 rad, then dwell. The dwell makes
# every run 4 s long (see docs/paper-reproduction.md for why 4 s).
# All keys are documented in docs/config.md.

# "anchors" is not read by jointsim: it only holds the YAML anchors the scenarios refer to.
anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  heavy: &heavy {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
  move_T1: &move_T1
    initial_position_rad: 0.0
    filter_cutoff_hz: 30.0
    moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]
  move_T05: &move_T05
    initial_position_rad: 0.0
    filter_cutoff_hz: 30.0
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  all_controllers: &all_controllers [feedback, feedforward, combined]

scenarios:
  - name: table-1
    title: "TABLE I. I = 1.0 kg·m², T = 1 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-2
    title: "TABLE II. I = 1.2 kg·m² (model 1.0), T = 1 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-3
    title: "TABLE III. I = 1.0 kg·m², T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: table-4
    title: "TABLE IV. I = 1.2 kg·m² (model 1.0), T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  # Beyond the tables: the model's inertia follows the plant's (no modelling error at 1.2).
  - name: table-2-model-follows
    title: "TABLE II with the model following the plant: I = 1.2 kg·m² (model 1.2), T = 1 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *heavy, model: *heavy, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-4-model-follows
    title: "TABLE IV with the model following the plant: I = 1.2 kg·m² (model 1.2), T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    joints: [{plant: *heavy, model: *heavy, gains: *paper_gains, trajectory: *move_T05}]
