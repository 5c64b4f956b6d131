# The escape envelope of the bundled validated seat (docs/envelope.md): for each speed and
# sink rate, the lowest altitude from which the recovery canopy is full 50 ft above the
# ground, found by bisection (about 12 runs a point; 32 points, 22 s on one thread).
schema: icarus-sweep/1
name: seu3a-envelope
case: ../cases/flight-300kt-5000ft.yaml
params: ../validated/seu3a-escape
axes:
  speed_keas: {from: 100, to: 450, step: 50}
  sink_rate_ft_s: [0, 50, 100, 150]
minimum_safe_altitude:
  clearance_ft: 50
  altitude_ft: [10, 5000]
  tolerance_ft: 10
end_time_s: 15
end_after_full_inflation_s: 1   # TR-3098's sequence ends at full inflation; every figure but the descent rate is settled by then
