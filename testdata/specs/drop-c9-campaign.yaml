# Channel spec of one drop of a C-9 campaign (docs/drop-campaign.md): the ballast
# payload carries a 20 Hz sensor box strapped on in an orientation nobody measured, so
# only its orientation-free channels are used, |f| and |omega|, and a barometric
# altimeter with its lag; a separate 200 Hz logger gives only the opening's peak |f|,
# and tracking a steady descent rate over 12-18 s. Used by
# scripts/make-drop-campaign.sh to make the campaign's raw logger files.
schema: icarus-record/1
id: drop-c9-campaign
kind: drop
case: ../../configs/cases/drop-test-c9.yaml
description: One drop of a C-9 campaign, 20 Hz box and baro, 200 Hz peak logger, tracked descent rate
time_zero_s: 0.0
channels:
  box_a: {quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  box_w: {quantity: angular_rate, body: payload, axis: magnitude, unit: deg/s, sigma: 1.0, sampling: {rate_hz: 20, t_start_s: 0.0, t_end_s: 20.0}}
  baro: {quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5, lag_s: 0.4, sampling: {rate_hz: 10, t_start_s: 0.0, t_end_s: 20.0}}
observations:
  opening_peak: {kind: peak, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.1, window_s: [0.0, 3.0], rate_hz: 200}
  descent_rate: {kind: mean, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1, window_s: [12.0, 18.0]}
