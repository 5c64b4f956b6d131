# Fit of the bundled sled-300kt synthetic record (testdata/records/sled-300kt): the
# catapult and rocket thrust scales, the DART force, the drogue and recovery chute
# filling distances and the riser spring rate, with the record's clock offset and the
# seat z accelerometer bias as nuisances. Truth: testdata/README.md.
schema: icarus-fit/1
name: sled-300kt
tests:
  - record: ../../testdata/records/sled-300kt
parameters:
  - {id: T_C_scale, lower: 0.8, upper: 1.2, scale: 0.01}
  - {id: T_R_scale, lower: 0.8, upper: 1.2, scale: 0.01}
  - {id: F_ADART, lower: 200, upper: 900, scale: 10}
  - {id: k_DC, lower: 20, upper: 80, scale: 1}
  - {id: k_RC, lower: 80, upper: 250, scale: 2}
  - {id: k_SRC, lower: 200, upper: 800, scale: 10}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
  - {id: bias.seat_az, initial: 0.0, lower: -0.5, upper: 0.5, scale: 0.01}
channels:
  riser_right_load: {loss: huber, loss_scale: 3}
  riser_left_load: {loss: huber, loss_scale: 3}
optimizer:
  method: levenberg_marquardt
  max_iterations: 50
  diff: {method: central, relative_step: 1e-4}
