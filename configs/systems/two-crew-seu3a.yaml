# Two crew members ejected side by side: two SEU-3/A seats (configs/systems/seu3a.yaml,
# each the whole escape sequence with its own recovery chute) in one aircraft, each at
# its own cockpit position. Their channels and events carry their names
# (pilot.seat.ax, copilot.rail_exit). Both are fired at handle pull; a sequenced
# ejection delays one with `handle_pull_delay_s` (docs/configuration.md).
schema: icarus-system/1
name: two SEU-3/A seats side by side (representative)
components:
  - ejection_seat:
      name: pilot
      system: seu3a.yaml
      r_AC_ft: [14.0, 1.0, -1.25]   # APCS: left seat, 1.25 ft left of the centreline; assumed
  - ejection_seat:
      name: copilot
      system: seu3a.yaml
      r_AC_ft: [14.0, 1.0, 1.25]    # right seat; assumed
