# expect: (top level): expected a mapping of keys, got 'jointd'
# at: 5:1
# tools: jointd jointsim
# a lone word
jointd
