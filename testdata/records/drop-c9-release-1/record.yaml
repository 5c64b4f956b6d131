schema: icarus-record/1
id: drop-c9-release-1
kind: drop
case: ../../../configs/cases/drop-test-c9-release.yaml
description: A drop of the C-9 from release, imported from the box logger's file
time_zero_s: 0
channels:
  box_a:
    quantity: specific_force
    body: payload
    axis: magnitude
    location_ft: [0.3, 0.2, -0.4]
    unit: g
    sigma: 0.05
    lowpass_hz: 8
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
    value: 6.98519035042
    window_s: [0, 8]
    rate_hz: 200
    quantity: specific_force
    body: payload
    axis: magnitude
    location_ft: [0.3, 0.2, -0.4]
    unit: g
    sigma: 0.1
  descent_rate:
    kind: mean
    value: -6.19580349035
    window_s: [12, 18]
    quantity: velocity
    body: payload
    axis: y
    frame: earth
    unit: m/s
    sigma: 0.1
synth:
  program: icarus 0.1.0
  command: icarus import testdata/logs/release-1.csv --map testdata/logs/release-1-map.yaml -o testdata/records/drop-c9-release-1
  log: testdata/logs/release-1.csv
  log_hash: sha256:643937267b2d3983e3ba129f66868d47524eb5091ec7dfe574216c9e86031a08
  map: testdata/logs/release-1-map.yaml
  map_hash: sha256:94039e0f44b781aca25d352cb005268e87564747bfd9d3161c19428340844192
  rows: 1001 read, 420 kept
  release: "detected at 29.9705 s of the log: the record's time zero"
  window: 28.4705 to 49.4705 s of the log
  dropped: "1 row(s) outside the window that could not be read; the first: testdata/logs/release-1.csv:104:1: time: time 5 s does not increase (the row before is at 5 s)"
