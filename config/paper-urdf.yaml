# config/paper.yaml with the pendulum as a URDF: the same experiment (Kongthon, Tables I–IV) on the
# rigid-body path (Orocos KDL's RNE for the feedforward, the coupled RK4 plant on its forward
# dynamics), run by: jointsim --config config/paper-urdf.yaml
# config/pendulum.urdf is the paper's pendulum (I = 1.0 kg·m², mgl = 1.0 N·m, b = 1.0), and
# config/pendulum-heavy.urdf the same with I = 1.2 kg·m²: the modelling error of Tables II and IV
# is arm.plant_urdf (the simulated arm) heavier than arm.urdf (the controller's model).
# Every run's table equals config/paper.yaml's to 1e-9 (tests/unit/sim). Keys: docs/config.md.

anchors:
  nominal: &nominal {urdf: pendulum.urdf, base_link: base_link, tip_link: pendulum}
  heavy_plant: &heavy_plant {urdf: pendulum.urdf, plant_urdf: pendulum-heavy.urdf, base_link: base_link, tip_link: pendulum}
  heavy: &heavy {urdf: pendulum-heavy.urdf, base_link: base_link, tip_link: pendulum}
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
    arm: *nominal
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-2
    title: "TABLE II. I = 1.2 kg·m² (model 1.0), T = 1 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *heavy_plant
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-3
    title: "TABLE III. I = 1.0 kg·m², T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *nominal
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T05}]
  - name: table-4
    title: "TABLE IV. I = 1.2 kg·m² (model 1.0), T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *heavy_plant
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T05}]
  # Beyond the tables: the model's inertia follows the plant's (no modelling error at 1.2).
  - name: table-2-model-follows
    title: "TABLE II with the model following the plant: I = 1.2 kg·m² (model 1.2), T = 1 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *heavy
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T1}]
  - name: table-4-model-follows
    title: "TABLE IV with the model following the plant: I = 1.2 kg·m² (model 1.2), T = 0.5 s"
    controllers: *all_controllers
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *heavy
    joints: [{name: joint1, gains: *paper_gains, trajectory: *move_T05}]
