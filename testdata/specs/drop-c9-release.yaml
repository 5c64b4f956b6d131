# Channel spec of a parachute drop test of a ballast payload under a C-9 canopy from
# its release (configs/cases/drop-test-c9-release.yaml: free fall, pilot chute, lines
# paying out, the fill): the payload's accelerometers and pitch gyro, riser load
# links, tracking of the canopy (once it is out of the pack) and the payload, all from
# time zero at release.
schema: icarus-record/1
id: drop-c9-release
kind: drop
case: ../../configs/cases/drop-test-c9-release.yaml
description: Parachute drop test of a ballast payload from release, payload instrumentation, riser load links, tracking
time_zero_s: 0.0
channels:
  payload_ax: {quantity: specific_force, body: payload, axis: x, location_ft: [0.2, 0.0, -0.3], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  payload_ay: {quantity: specific_force, body: payload, axis: y, location_ft: [0.2, 0.0, -0.3], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  payload_az: {quantity: specific_force, body: payload, axis: z, location_ft: [0.2, 0.0, -0.3], unit: g, sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  payload_q: {quantity: angular_rate, body: payload, axis: y, unit: deg/s, sigma: 2.0, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  riser_right_load: {quantity: line_tension, line: riser_right, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  riser_left_load: {quantity: line_tension, line: riser_left, unit: lbf, sigma: 10.0, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 8.0}}
  canopy_track_x: {quantity: position, body: canopy, axis: x, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 2.0, t_end_s: 20.0}}
  payload_track_x: {quantity: position, body: payload, axis: x, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  canopy_track_y: {quantity: position, body: canopy, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 2.0, t_end_s: 20.0}}
  payload_track_y: {quantity: position, body: payload, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
events:
  canopy.line_stretch: {sigma_s: 0.01}
  canopy.full_inflation: {sigma_s: 0.01}
