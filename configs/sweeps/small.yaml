# A small escape envelope of the bundled seat (the test suite runs it in seconds): the
# 300 KEAS / 5,000 ft ejection at two speeds and two sink rates, and, for each, the
# lowest altitude from which the canopy is full 50 ft above the ground (docs/envelope.md).
schema: icarus-sweep/1
name: small
case: ../cases/flight-300kt-5000ft.yaml
params: ../validated/seu3a-escape     # the accepted values of the bundled system validation
axes:
  speed_keas: [150, 300]
  sink_rate_ft_s: [0, 100]
minimum_safe_altitude:
  clearance_ft: 50
  altitude_ft: [50, 2000]
  tolerance_ft: 10
end_time_s: 12
end_after_full_inflation_s: 1   # TR-3098's sequence ends at full inflation; every figure but the descent rate is settled by then
