# expect: TODO
# at: TODO
# tools: jointd jointsim
# a list at the top level
- controller: combined
- backend: sim
