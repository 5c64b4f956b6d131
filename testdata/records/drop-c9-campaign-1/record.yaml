schema: icarus-record/1
id: drop-c9-campaign-1
kind: drop
case: ../../../configs/cases/drop-test-c9.yaml
description: Drop 1 of the C-9 campaign, imported from the box logger's file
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
    value: 6.03317495402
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
    value: -5.80893086962
    window_s: [12, 18]
    quantity: velocity
    body: payload
    axis: y
    frame: earth
    unit: m/s
    sigma: 0.1
synth:
  program: icarus 0.1.0
  command: icarus import testdata/logs/drop-1.csv --map testdata/logs/drop-1-map.yaml -o testdata/records/drop-c9-campaign-1
  log: testdata/logs/drop-1.csv
  log_hash: sha256:661cadf0d92bf0f24b26e8d39e697504016cee39c2a057488af2e84bdd0effe4
  map: testdata/logs/drop-1-map.yaml
  map_hash: sha256:3ca28021af3935791f2d2928382bc9a96c7f1978ad3e3bd6e82442c351f5a142
  rows: 401 read, 401 kept
