# expect: (top level): expected a mapping of keys, got a list
# at: 5:1
# tools: jointd jointsim
# a list at the top level
- controller: combined
- backend: sim
