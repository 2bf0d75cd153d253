# expect: (top level): the file has no settings; expected a mapping of keys
# at: 1:1
# tools: jointd jointsim
# a file with nothing but comments
# controller: combined
