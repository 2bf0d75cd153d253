# expect: arm.controller_model: pendulums is for jointsim scenarios (a comparison); allowed: urdf
# at: 6:82
# tools: jointd-simdrive
# jointd-simdrive reads arm: as jointd does: controller_model pendulums is a jointsim comparison
mode: lockstep
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool, controller_model: pendulums}
nodes:
  - {node_id: 1, joint: shoulder}
  - {node_id: 2, joint: elbow}
