# expect: TODO
# at: TODO
# tools: jointd jointsim
# a file with nothing but comments
# controller: combined
