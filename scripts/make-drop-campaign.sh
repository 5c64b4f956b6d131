#!/usr/bin/env bash
# Makes the worked example of docs/drop-campaign.md: three drops of one C-9 canopy with
# ballast payloads of different mass, as a test house's loggers write them.
# 1. icarus synth: each drop's record at its truth (testdata/README.md, "Drop campaign"):
#    shared canopy k_RC 135 ft, n 2.3, CDS_RC_scale 1.05; per drop the payload mass scale
#    and the logger clock's lag; white noise of each channel's sigma, seed = the drop.
# 2. The record's telemetry rewritten in the box logger's own layout (testdata/logs/
#    drop-N.csv): ';' separated, decimal comma, a names line and a Latin-1 units line,
#    clock time with a date, a temperature column nothing uses, the baro's empty cells.
# 3. Its map (testdata/logs/drop-N-map.yaml), with the 200 Hz logger's peak and the
#    tracked descent rate typed in as observations.
# 4. icarus import: testdata/records/drop-c9-campaign-N, what the fit reads.
# Usage: bash scripts/make-drop-campaign.sh (after a build; deterministic).
set -euo pipefail
cd "$(dirname "$0")/.."
icarus=${ICARUS:-build/bin/icarus}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
masses=(0.90 1.00 1.15)
offsets=(0.030 -0.020 0.045)
clocks=("10:15:02" "11:02:47" "13:40:10")
for i in 1 2 3; do
  m=${masses[$((i - 1))]}
  off=${offsets[$((i - 1))]}
  "$icarus" synth configs/cases/drop-test-c9.yaml --like testdata/specs/drop-c9-campaign.yaml --id "drop-$i" \
    --seed "$i" --time-offset "$off" --set k_RC=135 --set n=2.3 --set CDS_RC_scale=1.05 --set "m_P_scale=$m" \
    -o "$tmp/drop-$i" -q
  # the box logger's file: clock time from its start, ';' and decimal comma, Latin-1 units
  start=${clocks[$((i - 1))]}
  {
    printf 'Zeit;Temp;a_abs;w_abs;p_alt\n'
    printf 'hh:mm:ss,zzz;\xb0C;g;\xb0/s;m\n'
    awk -F, -v start="$start" 'NR > 1 {
      split(start, hms, ":"); ms = (hms[1] * 3600 + hms[2] * 60 + hms[3]) * 1000 + int($1 * 1000 + 0.5)
      clock = sprintf("2026-11-03 %02d:%02d:%02d,%03d", int(ms / 3600000), int(ms / 60000) % 60, int(ms / 1000) % 60, ms % 1000)
      a = $2; w = $3; p = $4; gsub(/\./, ",", a); gsub(/\./, ",", w); gsub(/\./, ",", p)
      printf "%s;21,%d;%s;%s;%s\n", clock, NR % 10, a, w, p }' "$tmp/drop-$i/telemetry.csv"
  } > "testdata/logs/drop-$i.csv"
  value_of() { awk -v name="  $1:" '$0 == name { f = 1; next } f && /value:/ { print $2; exit }' "$tmp/drop-$i/record.yaml"; }
  peak=$(value_of opening_peak)
  descent=$(value_of descent_rate)
  cat > "testdata/logs/drop-$i-map.yaml" <<MAP
# How to read testdata/logs/drop-$i.csv, the box logger's file of drop $i (made by
# scripts/make-drop-campaign.sh; docs/drop-campaign.md). time_zero_s is line stretch
# as the film shows it (the log starts there); the logger clock's own lag is fitted.
schema: icarus-import/1
format: {separator: ';', decimal: ',', header_lines: 2, names_line: 1, units_line: 2, encoding: latin1}
time: {column: Zeit, format: clock}
record:
  id: drop-c9-campaign-$i
  kind: drop
  case: ../../configs/cases/drop-test-c9.yaml
  description: Drop $i of the C-9 campaign, imported from the box logger's file
  time_zero_s: 0.0
channels:
  box_a: {column: a_abs, raw_unit: g, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05}
  box_w: {column: w_abs, raw_unit: °/s, quantity: angular_rate, body: payload, axis: magnitude, unit: deg/s, sigma: 1.0}
  baro: {column: p_alt, raw_unit: m, quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5, lag_s: 0.4}
observations:
  # read off the 200 Hz peak logger, and the tracking
  opening_peak: {kind: peak, value: $peak, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.1, window_s: [0.0, 3.0], rate_hz: 200}
  descent_rate: {kind: mean, value: $descent, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1, window_s: [12.0, 18.0]}
MAP
  "$icarus" import "testdata/logs/drop-$i.csv" --map "testdata/logs/drop-$i-map.yaml" -o "testdata/records/drop-c9-campaign-$i"
done
