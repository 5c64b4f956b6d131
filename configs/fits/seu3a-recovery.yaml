# System validation of the bundled SEU-3/A-like seat, stage 2 of 2: the recovery chute,
# with stage 1's escape-phase values held (`--set`, as scripts/system-validation.sh
# runs it). The whole drop test of the man and canopy, and the whole records of the
# three sled runs and the zero/zero stand test (risers, the man's accelerometer and
# film after separation; the seat channels stay in, at the held values): one recovery
# chute filling distance, drag-area exponent and riser rate for all five. Each
# record's seat biases and clock offset are its own again (stage 1 fitted them on the
# escape window only). Truth: testdata/README.md.
schema: icarus-fit/1
name: seu3a-recovery
tests:
  - record: ../../testdata/records/drop-man-chute
  - record: ../../testdata/records/zero-zero
  - record: ../../testdata/records/sled-150kt
  - record: ../../testdata/records/sled-300kt
  - record: ../../testdata/records/sled-450kt
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
  - {id: bias.seat_ax, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_ay, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_az, lower: -0.5, upper: 0.5, scale: 0.01}
channels:
  # the drogue's bridle load is stage 1's (the escape window holds its deployment); over
  # the whole record it follows the seat alone under its drogue after separation, whose
  # aerodynamics neither stage fits (its residuals at 450 kt are correlated: runs z -3.3)
  bridle_load: {weight: 0}
optimizer:
  method: levenberg_marquardt
  max_iterations: 60
  # A grid over the canopy's filling distance and exponent first (every 10 ft, every
  # 0.5; k_SRC at its start), then the local fit from its lowest point (docs/fitting.md,
  # "A scan for a timing parameter"): the opening's snatch in model and record must line
  # up before Levenberg-Marquardt sees the way. Measured (session 28), from the corners
  # (k_RC, n, k_SRC) = (87.5, 3.475, 235) and (262.5, 1.025, 865) of the box: without the
  # scan both end elsewhere (60 iterations creeping to k_RC 112, or k_SRC at its 1,000
  # bound; s^2 27-163, NOT ADEQUATE); with it both find the truth, and so do those
  # corners and the nominal start on records made at (200, 2.6, 320) and (90, 1.5, 700),
  # each in 70-80 s on two cores.
  scan: {k_RC: 26, n: 8}
