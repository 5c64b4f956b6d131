# Channel spec of a drop of the ballast payload under a C-9 canopy as a test house logs
# it (issue "Real test articles and real telemetry"): a 20 Hz box giving |f| (the one
# orientation-free channel) and a barometric altitude with its lag, and, from a separate
# 200 Hz logger, only the peak |f| of the opening; tracking gives a steady descent rate.
# The peak and the descent rate are scalar observations: one residual each.
schema: icarus-record/1
id: drop-c9-peak
kind: drop
case: ../../configs/cases/drop-test-c9.yaml
description: Drop test, 20 Hz box |f| and baro, 200 Hz logger peak, tracked descent rate
time_zero_s: 0.0
channels:
  box_a: {quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  baro: {quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5, lag_s: 0.4, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 20.0}}
observations:
  opening_peak: {kind: peak, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.1, window_s: [0.0, 3.0], rate_hz: 200}
  descent_rate: {kind: mean, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1, window_s: [12.0, 18.0]}
