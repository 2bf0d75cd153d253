# expect: (top level): not valid YAML: a tab; allowed: spaces (YAML does not allow tabs for indentation)
# at: 13:1
# tools: jointd jointsim
# a tab before a list entry: yaml-cpp's own message is "illegal block entry", a column later
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
	- name: elbow
