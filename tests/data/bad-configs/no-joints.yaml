# expect: joints: expected 1 to 8 joints, got 0
# at: 9:9
# tools: jointd jointsim
# an empty joint list
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints: []
