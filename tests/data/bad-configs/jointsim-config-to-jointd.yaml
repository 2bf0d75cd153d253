# expect: scenarios: this is a jointsim simulation config, read by jointsim --config, not a jointd config; allowed: run it with jointsim --config, or give jointd --config a jointd config (docs/config.md)
# at: 5:1
# tools: jointd
# a jointsim simulation config given to jointd: named for what it is, not as a jointd config missing 'controller'
scenarios:
  - name: s
    title: "a scenario"
