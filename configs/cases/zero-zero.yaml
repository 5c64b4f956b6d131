# Zero/zero: the seat fired from a static cockpit on the ground (test stand).
schema: icarus-case/1
name: zero-zero
system: ../systems/seu3a.yaml
carrier:
  stand:
    elevation_ft: 5.0      # aircraft C.G. 5 ft above the ground; assumed
    pitch_deg: 0.0
terrain_elevation_ft: 0.0
end:
  time_s: 30.0
output:
  rate_hz: 1000
