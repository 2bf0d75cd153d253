# expect: TODO
# at: TODO
# tools: jointd-simdrive
# two simulated drives on one node-ID
mode: lockstep
nodes:
  - {node_id: 1}
  - {node_id: 1}
