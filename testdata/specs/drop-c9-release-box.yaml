# Channel spec of a drop from release with a 20 Hz sensor box (docs/drop-campaign.md,
# "From release, step by step"): the ballast payload of configs/systems/drop-test-c9.yaml
# hangs under the aircraft with its box logging, is released at time zero, falls, its
# pilot chute opens the pack t_deploy later, the lines pay out, the canopy fills. Only
# the box's orientation-free channels (|f|, |omega|, the barometric altitude with its
# lag) from 30 s before the release to 20 s after, a 200 Hz peak logger's one number and
# a tracked descent rate. Used by scripts/make-drop-campaign.sh to make the box's file.
schema: icarus-record/1
id: drop-c9-release-box
kind: drop
case: ../../configs/cases/drop-test-c9-release.yaml
description: A drop from release, 20 Hz box and baro, 200 Hz peak logger, tracked descent rate
time_zero_s: 0.0
channels:
  box_a: {quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05, lowpass_hz: 8, sampling: {rate_hz: 20, t_start_s: -30.0, t_end_s: 20.0}}
  box_w: {quantity: angular_rate, body: payload, axis: magnitude, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: -30.0, t_end_s: 20.0}}
  baro: {quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5, lag_s: 0.4, sampling: {rate_hz: 10, t_start_s: -30.0, t_end_s: 20.0}}
observations:
  opening_peak: {kind: peak, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.1, window_s: [0.0, 8.0], rate_hz: 200}
  descent_rate: {kind: mean, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1, window_s: [12.0, 18.0]}
