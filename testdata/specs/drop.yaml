# Channel spec of a parachute drop test (man alone and recovery canopy released at
# speed): manikin accelerometers, riser load links, tracking of the canopy and the man.
schema: icarus-record/1
id: drop
kind: drop
case: ../../configs/cases/drop-man-chute.yaml
description: Parachute drop test, manikin instrumentation, riser load links, tracking
time_zero_s: 0.0
channels:
  man_ax: {quantity: specific_force, body: man, axis: x, location_ft: [0.3, 0.5, 0.0], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  man_ay: {quantity: specific_force, body: man, axis: y, location_ft: [0.3, 0.5, 0.0], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  man_az: {quantity: specific_force, body: man, axis: z, location_ft: [0.3, 0.5, 0.0], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  man_q: {quantity: angular_rate, body: man, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  riser_right_load: {quantity: line_tension, line: riser_right, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  riser_left_load: {quantity: line_tension, line: riser_left, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  chute_track_x: {quantity: position, body: chute, axis: x, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  man_track_x: {quantity: position, body: man, axis: x, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  chute_track_y: {quantity: position, body: chute, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  man_track_y: {quantity: position, body: man, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
events:
  full_inflation: {sigma_s: 0.01}
