# Canopy opening from the bundled C-9 drop record (testdata/records/drop-test-c9), a
# system of components: the filling distance k_RC, the drag-area exponent n and the
# riser spring rate k_SRC over the opening and 3 s of descent, from the nominal start
# (k_RC 150, n 2, k_SRC 400). Result: k_RC 134.97 +- 0.03, n 2.0012 +- 0.0009, k_SRC
# 429.87 +- 0.06 against the truth 135, 2, 430; s^2 = 0.99 on 9,248 dof.
schema: icarus-fit/1
name: drop-test-c9
tests:
  - record: ../../testdata/records/drop-test-c9
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}
channels:
  default: {window_s: [0.0, 3.0]}
optimizer:
  method: levenberg_marquardt
  max_iterations: 50
