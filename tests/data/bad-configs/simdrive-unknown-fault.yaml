# expect: faults[0].kind: value 'explode' is not allowed; allowed: one of drive_fault, go_silent, malformed_frame, drop_boot_up, sdo_abort, refuse_fault_reset, refuse_mapping, mode_never_reached
# at: 7:12
# tools: jointd-simdrive
# a fault kind that does not exist
mode: lockstep
faults:
  - {kind: explode, at_s: 1.0}
