# Recovery subsystem drop test: man alone + recovery chute released at 150 KTAS,
# level, at 5,000 ft; the run starts at spreader-gun fire (sec. III.G phases 3-5).
schema: icarus-case/1
name: drop-man-chute
system: ../systems/seu3a.yaml
start:
  stage: man_chute
  speed_ktas: 150.0
  altitude_ft: 5000.0
  flight_path_deg: 0.0
  heading_deg: 0.0
terrain_elevation_ft: 0.0
end:
  time_s: 20.0
output:
  rate_hz: 200
