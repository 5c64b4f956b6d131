# The fit whose folder the report tests read (tests/test_report.cpp, CTest fixture
# report_fit): the bundled catapult-phase spec cut to a few iterations, with a profile,
# made once per ctest run. What the report shows is tested, not how well it fits.
schema: icarus-fit/1
name: report-fixture
tests:
  - record: ../testdata/records/sled-300kt
parameters:
  - {id: T_C_scale, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: T_R_scale, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: F_ADART, lower: 200, upper: 900, scale: 10}
  - {id: CF_S_scale, lower: 0.5, upper: 1.5, scale: 0.01}
  - {id: k_DC, lower: 20, upper: 80, scale: 1}
  - {id: k_SDC, lower: 300, upper: 2000, scale: 10}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
  - {id: bias.seat_az, initial: 0.0, lower: -0.5, upper: 0.5, scale: 0.01}
channels:
  default: {window_s: [0.0, 0.5]}
  events: {window_s: [0.0, 0.5]}
profiles: [k_DC]
profile_points: 3
optimizer:
  method: levenberg_marquardt
  max_iterations: 6
  diff: {method: central, relative_step: 1e-5}
