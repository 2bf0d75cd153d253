# expect: nodes[1].node_id: node 1 is configured twice; allowed: each node-ID once per interface
# at: 8:6
# tools: jointd-simdrive
# two simulated drives on one node-ID
mode: lockstep
nodes:
  - {node_id: 1}
  - {node_id: 1}
