# The fit spec of this validated case, as run (from out/fit-seu3a-recovery); its record paths are relative to this folder.
schema: icarus-fit/1
name: seu3a-recovery
tests:
  - record: ../../../testdata/records/drop-man-chute
  - record: ../../../testdata/records/zero-zero
  - record: ../../../testdata/records/sled-150kt
  - record: ../../../testdata/records/sled-300kt
  - record: ../../../testdata/records/sled-450kt
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
  - {id: bias.seat_ax, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_ay, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_az, lower: -0.5, upper: 0.5, scale: 0.01}
channels:
  bridle_load: {weight: 0}
optimizer:
  method: levenberg_marquardt
  max_iterations: 60
  scan: {k_RC: 26, n: 8}
