# expect: TODO
# at: TODO
# tools: jointd jointsim
# a lone word
jointd
