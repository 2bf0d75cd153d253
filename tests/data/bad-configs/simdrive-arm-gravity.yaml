# expect: arm.gravity_m_s2: expected [x, y, z] in m/s² (the base link's frame), got 2 numbers
# at: 6:96
# tools: jointd-simdrive
# gravity as two numbers: jointd-simdrive gives jointd's message for arm:
mode: lockstep
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool, gravity_m_s2: [0, -9.81]}
nodes:
  - {node_id: 1, joint: shoulder}
  - {node_id: 2, joint: elbow}
