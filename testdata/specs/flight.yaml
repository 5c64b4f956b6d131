# Channel spec of a flight ejection test below 7,000 ft / 14,000 ft (what `icarus synth`
# samples; see testdata/README.md): seat accelerometers and rate gyros, the aircraft's
# onboard camera for the first 0.5 s, ground radar of the seat/man and then the man,
# riser load links and a manikin chest accelerometer.
schema: icarus-record/1
id: flight
kind: flight
case: ../../configs/cases/flight-300kt-5000ft.yaml
description: Flight test, onboard instrumentation and ground tracking
time_zero_s: 0.0
channels:
  seat_ax: {quantity: specific_force, body: seat, axis: x, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.05, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_ay: {quantity: specific_force, body: seat, axis: y, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: -0.03, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_az: {quantity: specific_force, body: seat, axis: z, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100, noise: {bias: 0.02, dropout_fraction: 0.002}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_p: {quantity: angular_rate, body: seat, axis: x, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_q: {quantity: angular_rate, body: seat, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_r: {quantity: angular_rate, body: seat, axis: z, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 3.0}}
  seat_x_cam: {quantity: position, body: seat, axis: x, location_ft: [0.0, 1.6, 0.0], frame: carrier, unit: ft, sigma: 0.1, sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 0.5}}
  seat_y_cam: {quantity: position, body: seat, axis: y, location_ft: [0.0, 1.6, 0.0], frame: carrier, unit: ft, sigma: 0.1, sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 0.5}}
  seat_theta_cam: {quantity: attitude, body: seat, axis: theta, unit: deg, sigma: 1.0, sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 0.5}}
  seat_radar_x: {quantity: position, body: seat, axis: x, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  seat_radar_y: {quantity: position, body: seat, axis: y, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  seat_radar_z: {quantity: position, body: seat, axis: z, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  man_radar_x: {quantity: position, body: man, axis: x, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  man_radar_y: {quantity: position, body: man, axis: y, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  man_radar_z: {quantity: position, body: man, axis: z, frame: earth, unit: ft, sigma: 3.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 6.0}}
  bridle_load: {quantity: line_tension, line: drogue_bridle, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.1, t_end_s: 3.0}}
  riser_right_load: {quantity: line_tension, line: riser_right, unit: lbf, sigma: 10.0, lowpass_hz: 100, noise: {spike_fraction: 0.0005, spike_sigma: 8}, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  riser_left_load: {quantity: line_tension, line: riser_left, unit: lbf, sigma: 10.0, lowpass_hz: 100, noise: {spike_fraction: 0.0005, spike_sigma: 8}, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
  man_az: {quantity: specific_force, body: man, axis: z, location_ft: [0.3, 0.5, 0.0], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}
events:
  catapult_separation: {sigma_s: 0.0005}
  rail_exit: {sigma_s: 0.002}
  drogue_line_stretch: {sigma_s: 0.002}
  recovery_container_open: {sigma_s: 0.002}
  seat_man_separation: {sigma_s: 0.005}
  full_inflation: {sigma_s: 0.01}
