# Channel spec of a drop of the ballast payload under a C-9 canopy as a parachute test
# house instruments it (issue "Real test articles and real telemetry"): a 20 Hz
# sensor box strapped to the payload in an orientation nobody measured, which logs a
# triaxial accelerometer and gyros in its own axes, and the one orientation-free
# channel, |f|; the payload tracked in altitude. The box's channels name it (box: imu),
# so a fit may free its mounting (mount.imu.psi, .theta, .phi).
schema: icarus-record/1
id: drop-c9-box
kind: drop
case: ../../configs/cases/drop-test-c9.yaml
description: Drop test of a ballast payload, a 20 Hz box in unknown orientation, altitude tracking
time_zero_s: 0.0
channels:
  box_a: {quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_ax: {quantity: specific_force, body: payload, box: imu, axis: x, location_ft: [0.3, 0.2, -0.4], mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_ay: {quantity: specific_force, body: payload, box: imu, axis: y, location_ft: [0.3, 0.2, -0.4], mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_az: {quantity: specific_force, body: payload, box: imu, axis: z, location_ft: [0.3, 0.2, -0.4], mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_p: {quantity: angular_rate, body: payload, box: imu, axis: x, mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_q: {quantity: angular_rate, body: payload, box: imu, axis: y, mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_r: {quantity: angular_rate, body: payload, box: imu, axis: z, mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  box_w: {quantity: angular_rate, body: payload, axis: magnitude, mounting_deg: {psi: 35.0, theta: -20.0, phi: 110.0}, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 8.0}}
  payload_track_y: {quantity: position, body: payload, axis: y, frame: earth, unit: ft, sigma: 2.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
