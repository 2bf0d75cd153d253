# expect: TODO
# at: TODO
# tools: jointd-simdrive
# a fault kind that does not exist
mode: lockstep
faults:
  - {kind: explode, at_s: 1.0}
