schema: icarus-record/1
id: drop-population-1
kind: drop
case: ../../../configs/cases/drop-test-c9.yaml
description: Drop 1 of the population campaign, its own canopy, imported from the box logger's file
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
    value: 6.355614645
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
    value: -5.93166600666
    window_s: [12, 18]
    quantity: velocity
    body: payload
    axis: y
    frame: earth
    unit: m/s
    sigma: 0.1
synth:
  program: icarus 0.1.0
  command: icarus import testdata/logs/pop-1.csv --map testdata/logs/pop-1-map.yaml -o testdata/records/drop-population-1
  log: testdata/logs/pop-1.csv
  log_hash: sha256:b864a29c30c1c26157ee64a577af0e22d5d976c800c683b2fc1385b8ef4c1568
  map: testdata/logs/pop-1-map.yaml
  map_hash: sha256:6724524cc246d1c48e9b6991b826db5d89255cda43088313056c6c693d5631ba
  rows: 401 read, 401 kept
