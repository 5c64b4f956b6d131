# Channel spec of a rocket-sled ejection test (what `icarus synth` samples; see
# testdata/README.md). Record time zero is 0.1 s before handle pull (pre-trigger data).
schema: icarus-record/1
id: sled
kind: sled
case: ../../configs/cases/sled-300kt.yaml
description: Sled test, seat-pan accelerometers and rate gyros, 200 fps film, riser and bridle load links
time_zero_s: 0.1
channels:
  # seat-pan triaxial accelerometer (SMCS, ft from the seat/man C.G.): 1 kHz until separation
  seat_ax: {quantity: specific_force, body: seat, axis: x, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100,
            noise: {bias: 0.05, dropout_fraction: 0.002, spike_fraction: 0.0, spike_sigma: 10}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  seat_ay: {quantity: specific_force, body: seat, axis: y, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100,
            noise: {bias: -0.03, dropout_fraction: 0.002, spike_fraction: 0.0, spike_sigma: 10}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  seat_az: {quantity: specific_force, body: seat, axis: z, location_ft: [0.6, -0.9, 0.0], unit: g, sigma: 0.1, lowpass_hz: 100,
            noise: {bias: 0.02, dropout_fraction: 0.002, spike_fraction: 0.0, spike_sigma: 10}, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  # seat rate gyros
  seat_p: {quantity: angular_rate, body: seat, axis: x, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  seat_q: {quantity: angular_rate, body: seat, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  seat_r: {quantity: angular_rate, body: seat, axis: z, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 1000, t_start_s: 0.0, t_end_s: 1.4}}
  # 200 fps film from the sled: seat head-box target relative to the sled, and pitch
  seat_x_film: {quantity: position, body: seat, axis: x, frame: carrier, location_ft: [0.0, 1.6, 0.0], unit: ft, sigma: 0.05,
                sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 1.4}}
  seat_y_film: {quantity: position, body: seat, axis: y, frame: carrier, location_ft: [0.0, 1.6, 0.0], unit: ft, sigma: 0.05,
                sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 1.4}}
  seat_theta_film: {quantity: attitude, body: seat, axis: theta, unit: deg, sigma: 0.5, sampling: {rate_hz: 200, t_start_s: 0.0, t_end_s: 1.4}}
  # load links
  bridle_load: {quantity: line_tension, line: drogue_bridle, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 1000, t_start_s: 0.2, t_end_s: 1.4}}
  riser_right_load: {quantity: line_tension, line: riser_right, unit: lbf, sigma: 10.0, lowpass_hz: 100,
                     noise: {bias: 0.0, dropout_fraction: 0.0, spike_fraction: 0.0005, spike_sigma: 8}, sampling: {rate_hz: 1000, t_start_s: 1.5, t_end_s: 4.0}}
  riser_left_load: {quantity: line_tension, line: riser_left, unit: lbf, sigma: 10.0, lowpass_hz: 100,
                    noise: {bias: 0.0, dropout_fraction: 0.0, spike_fraction: 0.0005, spike_sigma: 8}, sampling: {rate_hz: 1000, t_start_s: 1.5, t_end_s: 4.0}}
  # chest accelerometer of the manikin after separation
  man_az: {quantity: specific_force, body: man, axis: z, location_ft: [0.3, 0.5, 0.0], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 1000, t_start_s: 1.5, t_end_s: 4.0}}
events:
  catapult_separation: {sigma_s: 0.0005}   # break wire
  rail_exit: {sigma_s: 0.002}              # film
  drogue_line_stretch: {sigma_s: 0.002}
  seat_man_separation: {sigma_s: 0.005}
  full_inflation: {sigma_s: 0.01}
