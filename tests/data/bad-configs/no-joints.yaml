# expect: TODO
# at: TODO
# tools: jointd jointsim
# an empty joint list
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints: []
