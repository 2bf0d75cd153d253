# Discretisation and delay: the paper's experiment on a 1 kHz zero-order hold with 0 and 1 tick of
# command delay, the paper's controllers and the compensated ones (`compensation`), for the
# nominal model (I = 1.0) and the paper's modelling error (plant I = 1.2, model 1.0).
# Run by: jointsim --config config/delay.yaml
# See docs/beyond-the-paper.md, "Discretisation and delay". All keys: docs/config.md.

anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  heavy: &heavy {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
  move_T1: &move_T1
    moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]
  move_T05: &move_T05
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  all_controllers: &all_controllers [feedback, feedforward, combined]

scenarios:
  - name: delay0-I10-T1-paper
    title: "I = 1.0, T = 1 s, delay 0, paper controller"
    controllers: *all_controllers
    delay_ticks: 0
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay0-I10-T1-comp
    title: "I = 1.0, T = 1 s, delay 0, compensated"
    controllers: *all_controllers
    delay_ticks: 0
    compensation: {delay_ticks: 0}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay1-I10-T1-paper
    title: "I = 1.0, T = 1 s, delay 1, paper controller"
    controllers: *all_controllers
    delay_ticks: 1
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay1-I10-T1-comp
    title: "I = 1.0, T = 1 s, delay 1, compensated"
    controllers: *all_controllers
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay0-I10-T05-paper
    title: "I = 1.0, T = 0.5 s, delay 0, paper controller"
    controllers: *all_controllers
    delay_ticks: 0
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay0-I10-T05-comp
    title: "I = 1.0, T = 0.5 s, delay 0, compensated"
    controllers: *all_controllers
    delay_ticks: 0
    compensation: {delay_ticks: 0}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay1-I10-T05-paper
    title: "I = 1.0, T = 0.5 s, delay 1, paper controller"
    controllers: *all_controllers
    delay_ticks: 1
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay1-I10-T05-comp
    title: "I = 1.0, T = 0.5 s, delay 1, compensated"
    controllers: *all_controllers
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay0-I12-T1-paper
    title: "plant I = 1.2, model 1.0, T = 1 s, delay 0, paper controller"
    controllers: *all_controllers
    delay_ticks: 0
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay0-I12-T1-comp
    title: "plant I = 1.2, model 1.0, T = 1 s, delay 0, compensated"
    controllers: *all_controllers
    delay_ticks: 0
    compensation: {delay_ticks: 0}
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay1-I12-T1-paper
    title: "plant I = 1.2, model 1.0, T = 1 s, delay 1, paper controller"
    controllers: *all_controllers
    delay_ticks: 1
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay1-I12-T1-comp
    title: "plant I = 1.2, model 1.0, T = 1 s, delay 1, compensated"
    controllers: *all_controllers
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: delay0-I12-T05-paper
    title: "plant I = 1.2, model 1.0, T = 0.5 s, delay 0, paper controller"
    controllers: *all_controllers
    delay_ticks: 0
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay0-I12-T05-comp
    title: "plant I = 1.2, model 1.0, T = 0.5 s, delay 0, compensated"
    controllers: *all_controllers
    delay_ticks: 0
    compensation: {delay_ticks: 0}
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay1-I12-T05-paper
    title: "plant I = 1.2, model 1.0, T = 0.5 s, delay 1, paper controller"
    controllers: *all_controllers
    delay_ticks: 1
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: delay1-I12-T05-comp
    title: "plant I = 1.2, model 1.0, T = 0.5 s, delay 1, compensated"
    controllers: *all_controllers
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *heavy, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
