schema: icarus-record/1
id: drop-c9-campaign-3
kind: drop
case: ../../../configs/cases/drop-test-c9.yaml
description: Drop 3 of the C-9 campaign, imported from the box logger's file
time_zero_s: 0
channels:
  box_a:
    quantity: specific_force
    body: payload
    axis: magnitude
    location_ft: [0.3, 0.2, -0.4]
    unit: g
    sigma: 0.05
  box_w:
    quantity: angular_rate
    body: payload
    axis: magnitude
    unit: deg/s
    sigma: 1
  baro:
    quantity: pressure_altitude
    body: payload
    unit: m
    sigma: 0.5
    lowpass_hz: 0.39788735773
observations:
  opening_peak:
    kind: peak
    value: 4.77779251425
    window_s: [0, 3]
    rate_hz: 200
    quantity: specific_force
    body: payload
    axis: magnitude
    location_ft: [0.3, 0.2, -0.4]
    unit: g
    sigma: 0.1
  descent_rate:
    kind: mean
    value: -6.33417919291
    window_s: [12, 18]
    quantity: velocity
    body: payload
    axis: y
    frame: earth
    unit: m/s
    sigma: 0.1
synth:
  program: icarus 0.1.0
  command: icarus import testdata/logs/drop-3.csv --map testdata/logs/drop-3-map.yaml -o testdata/records/drop-c9-campaign-3
  log: testdata/logs/drop-3.csv
  log_hash: sha256:b86ab64ca54c5f1b1deb9fb739c3d95055ac02948aaddf016c9bd486eee39f3b
  map: testdata/logs/drop-3-map.yaml
  map_hash: sha256:dac2c136ab0b73c1afcf8036433853491cb0f0b7e9d9720f87c65bb3a40914d4
  rows: 401 read, 401 kept
