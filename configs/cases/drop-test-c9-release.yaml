# The ballast payload of drop-test-c9 released packed from a slow aircraft, 80 KTAS
# level at 3,000 ft: free fall, the pilot chute launched 1 s after release, the lines
# paying out of the bag to line stretch, the fill (docs/formulation.md D-1). The run
# ends 20 s after release or at ground impact.
schema: icarus-case/1
name: drop-test-c9-release
system: ../systems/drop-test-c9.yaml
start:
  stage: release
  speed_ktas: 80.0
  altitude_ft: 3000.0
  flight_path_deg: 0.0
terrain_elevation_ft: 0.0
end:
  time_s: 20.0
output:
  rate_hz: 200
