# Joint fit of the three bundled sled records (150, 300 and 450 kt), escape phase
# (record time 0 to 0.5 s): thrust scales, DART force, seat/man aero force scale and
# drogue filling distance shared by all tests; each record's clock offset on its own.
# Starts 30 % away from the truth of testdata/README.md (the benchmark case).
schema: icarus-fit/1
name: sled-joint
tests:
  - record: ../../testdata/records/sled-150kt
  - record: ../../testdata/records/sled-300kt
  - record: ../../testdata/records/sled-450kt
parameters:
  - {id: T_C_scale, initial: 0.721, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: T_R_scale, initial: 1.248, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: F_ADART, initial: 392, lower: 200, upper: 900, scale: 10}
  - {id: CF_S_scale, initial: 1.365, lower: 0.5, upper: 1.5, scale: 0.01}
  - {id: k_DC, initial: 59.8, lower: 20, upper: 80, scale: 1}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
channels:
  default: {window_s: [0.0, 0.5]}
  bridle_load: {weight: 0}   # k_SDC is not fitted here
  events: {window_s: [0.0, 0.5]}
optimizer:
  method: levenberg_marquardt
  max_iterations: 60
