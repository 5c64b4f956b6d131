# Channel spec of a drogue-only test (seat/man released in free flight with the drogue at
# line stretch): seat accelerometers and rate gyros, the bridle load link, tracking.
schema: icarus-record/1
id: drogue
kind: flight
case: ../../configs/cases/drogue-seat-250kt.yaml
description: Drogue test, seat instrumentation, bridle load link, tracking
time_zero_s: 0.0
channels:
  seat_ax: {quantity: specific_force, body: seat, axis: x, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.05, dropout_fraction: 0.002}, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_ay: {quantity: specific_force, body: seat, axis: y, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: -0.03, dropout_fraction: 0.002}, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_az: {quantity: specific_force, body: seat, axis: z, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.02, dropout_fraction: 0.002}, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_p: {quantity: angular_rate, body: seat, axis: x, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_q: {quantity: angular_rate, body: seat, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_r: {quantity: angular_rate, body: seat, axis: z, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  bridle_load: {quantity: line_tension, line: drogue_bridle, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 4.0}}
  seat_track_x: {quantity: position, body: seat, axis: x, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 30.0}}
  seat_track_y: {quantity: position, body: seat, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 30.0}}
events:
  drogue_full_inflation: {sigma_s: 0.005}
