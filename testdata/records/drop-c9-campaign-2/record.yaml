schema: icarus-record/1
id: drop-c9-campaign-2
kind: drop
case: ../../../configs/cases/drop-test-c9.yaml
description: Drop 2 of the C-9 campaign, imported from the box logger's file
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
    value: 5.3472266936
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
    value: -6.04727957097
    window_s: [12, 18]
    quantity: velocity
    body: payload
    axis: y
    frame: earth
    unit: m/s
    sigma: 0.1
synth:
  program: icarus 0.1.0
  command: icarus import testdata/logs/drop-2.csv --map testdata/logs/drop-2-map.yaml -o testdata/records/drop-c9-campaign-2
  log: testdata/logs/drop-2.csv
  log_hash: sha256:b00605b1099b4101963c81569c2482cc65baedab29049ef7c5f99300c24967f2
  map: testdata/logs/drop-2-map.yaml
  map_hash: sha256:ba62db5221b7aebc8c5de780469dea20dcb25b1e8c7245d22b9092387b1507e4
  rows: 401 read, 401 kept
