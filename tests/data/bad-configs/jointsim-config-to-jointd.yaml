# expect: scenarios: this is a jointsim simulation config (scenarios, no backend), not a jointd config; allowed: run it with jointsim --config, or give jointd a config with a backend (config/sim.yaml, docs/config.md)
# at: 5:1
# tools: jointd
# a jointsim simulation config given to jointd (was: "missing required key 'controller'")
scenarios:
  - name: s
    title: "a scenario"
