# expect: nodes[1].joint: 'wrist' is no driven joint of the arm; allowed: shoulder, elbow
# at: 9:18
# tools: jointd-simdrive
# a node driving a joint the arm's URDF does not have
mode: lockstep
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
nodes:
  - {node_id: 1, joint: shoulder}
  - {node_id: 2, joint: wrist}
