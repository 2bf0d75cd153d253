# The paper's feedback rows against the simulated duration (docs/paper-reproduction.md, "Duration"):
# RMSE depends on how long the run is, E_max does not. Tables I–IV, feedback only, 3, 4 and 5 s.
# Run by: jointsim --config config/paper-duration.yaml   (4 s is config/paper.yaml's choice)
# All keys are documented in docs/config.md.

anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  heavy: &heavy {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}

scenarios:
  - name: 3s-table-1
    title: "3 s, TABLE I (T = 1.0 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.5}]}
  - name: 3s-table-2
    title: "3 s, TABLE II (T = 1.0 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.5}]}
  - name: 3s-table-3
    title: "3 s, TABLE III (T = 0.5 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 2.25}]}
  - name: 3s-table-4
    title: "3 s, TABLE IV (T = 0.5 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 2.25}]}
  - name: 4s-table-1
    title: "4 s, TABLE I (T = 1.0 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]}
  - name: 4s-table-2
    title: "4 s, TABLE II (T = 1.0 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]}
  - name: 4s-table-3
    title: "4 s, TABLE III (T = 0.5 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]}
  - name: 4s-table-4
    title: "4 s, TABLE IV (T = 0.5 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]}
  - name: 5s-table-1
    title: "5 s, TABLE I (T = 1.0 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 3.5}]}
  - name: 5s-table-2
    title: "5 s, TABLE II (T = 1.0 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 3.5}]}
  - name: 5s-table-3
    title: "5 s, TABLE III (T = 0.5 s, plant I = 1.0)"
    controllers: [feedback]
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 4.25}]}
  - name: 5s-table-4
    title: "5 s, TABLE IV (T = 0.5 s, plant I = 1.2)"
    controllers: [feedback]
    joints:
      - plant: *heavy
        model: *nominal
        gains: *paper_gains
        trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 4.25}]}
