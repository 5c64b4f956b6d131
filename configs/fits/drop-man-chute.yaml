# Recovery-chute opening from the bundled drop record (testdata/records/drop-man-chute):
# filling distance k_RC and riser spring rate k_SRC, with the drag-area exponent n
# tried at 1, 2, 3 and 4 (the report's integer exponents), over the opening and 3 s
# of descent. The man's pitch gyro and the riser load links ring on the undamped
# risers and make the cost multi-modal (docs/fitting.md, "Known limits"): they are
# left out here. From the nominal start: k_RC 135.0 +- 0.1, k_SRC 430.1 +- 0.5, n = 2.
schema: icarus-fit/1
name: drop-man-chute
tests:
  - record: ../../testdata/records/drop-man-chute
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}
  - {id: n, discrete: [1, 2, 3, 4]}
channels:
  default: {window_s: [0.0, 3.0]}
  man_q: {weight: 0}
  riser_right_load: {weight: 0}
  riser_left_load: {weight: 0}
profiles: [k_RC]
optimizer:
  method: levenberg_marquardt
  max_iterations: 50
