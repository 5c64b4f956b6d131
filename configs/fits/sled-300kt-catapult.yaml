# First stage of a sled-test fit (testdata/records/sled-300kt): the escape phase
# only, record time 0 to 1 s (the drogue deploys at 0.4 s after handle pull): catapult
# and rocket thrust scales, DART force, seat/man aerodynamic force scale, and the drogue
# (filling distance, bridle spring rate: its line stretch falls in the window), with
# the record clock offset and the seat accelerometers' three biases (a sled record's
# accelerometers carry a bias each, as the system validation fits them: with the x and y
# biases left out, their 0.05 and -0.03 g went into CF_S_scale and the fit was not
# adequate, s^2 1.09). Truth: testdata/README.md.
schema: icarus-fit/1
name: sled-300kt-catapult
tests:
  - record: ../../testdata/records/sled-300kt
parameters:
  - {id: T_C_scale, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: T_R_scale, lower: 0.6, upper: 1.4, scale: 0.01}
  - {id: F_ADART, lower: 200, upper: 900, scale: 10}
  - {id: CF_S_scale, lower: 0.5, upper: 1.5, scale: 0.01}
  - {id: k_DC, lower: 20, upper: 80, scale: 1}
  - {id: k_SDC, lower: 300, upper: 2000, scale: 10}
  - {id: time_offset, initial: 0.0, lower: -0.01, upper: 0.01, scale: 0.0005}
  - {id: bias.seat_ax, initial: 0.0, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_ay, initial: 0.0, lower: -0.5, upper: 0.5, scale: 0.01}
  - {id: bias.seat_az, initial: 0.0, lower: -0.5, upper: 0.5, scale: 0.01}
channels:
  default: {window_s: [0.0, 1.0]}
  events: {window_s: [0.0, 1.0]}
optimizer:
  method: levenberg_marquardt
  max_iterations: 50
  diff: {method: central, relative_step: 1e-5}
