# expect: TODO
# at: TODO
# tools: jointd jointsim
# an empty file
