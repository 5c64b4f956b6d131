# Drogue test: the seat/man released at 250 KTAS, level, at 20,000 ft with its drogue
# chute at line stretch; no sequencer, no recovery chute (sec. III.E alone).
schema: icarus-case/1
name: drogue-seat-250kt
system: ../systems/seu3a.yaml
start:
  stage: seat_drogue
  speed_ktas: 250.0
  altitude_ft: 20000.0
  flight_path_deg: 0.0
  heading_deg: 0.0
terrain_elevation_ft: 0.0
end:
  time_s: 60.0
output:
  rate_hz: 200
