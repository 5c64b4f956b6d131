# The fit spec of this validated case, as run (from out/fit-drop-test-c9); its record paths are relative to this folder.
schema: icarus-fit/1
name: drop-test-c9
tests:
  - record: ../../../testdata/records/drop-test-c9
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}
channels:
  default: {window_s: [0.0, 3.0]}
optimizer:
  method: levenberg_marquardt
  max_iterations: 50
