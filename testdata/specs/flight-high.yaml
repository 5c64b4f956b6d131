# Channel spec of a high-altitude flight ejection test (drogue descent to the 14,000 ft
# aneroid): seat instrumentation for 3 s, ground radar of the seat/man and the man at
# 10 Hz to 90 s, bridle and riser load links at 200 Hz.
schema: icarus-record/1
id: flight-high
kind: flight
case: ../../configs/cases/flight-200kt-20000ft.yaml
description: High-altitude flight test, onboard instrumentation and ground tracking
time_zero_s: 0.0
channels:
  seat_ax: {quantity: specific_force, body: seat, axis: x, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.05, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_ay: {quantity: specific_force, body: seat, axis: y, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: -0.03, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_az: {quantity: specific_force, body: seat, axis: z, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.02, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_p: {quantity: angular_rate, body: seat, axis: x, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_q: {quantity: angular_rate, body: seat, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_r: {quantity: angular_rate, body: seat, axis: z, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_radar_x: {quantity: position, body: seat, axis: x, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  seat_radar_y: {quantity: position, body: seat, axis: y, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  seat_radar_z: {quantity: position, body: seat, axis: z, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  man_radar_x: {quantity: position, body: man, axis: x, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  man_radar_y: {quantity: position, body: man, axis: y, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  man_radar_z: {quantity: position, body: man, axis: z, frame: earth, unit: ft, sigma: 5.0, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 90.0}}
  bridle_load: {quantity: line_tension, line: drogue_bridle, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 200, t_start_s: 0.1, t_end_s: 90.0}}
  riser_right_load: {quantity: line_tension, line: riser_right, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 200, t_start_s: 30.0, t_end_s: 90.0}}
  riser_left_load: {quantity: line_tension, line: riser_left, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 200, t_start_s: 30.0, t_end_s: 90.0}}
events:
  catapult_separation: {sigma_s: 0.0005}
  drogue_line_stretch: {sigma_s: 0.002}
  recovery_container_open: {sigma_s: 0.01}
  seat_man_separation: {sigma_s: 0.01}
  full_inflation: {sigma_s: 0.02}
