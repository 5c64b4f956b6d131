#!/usr/bin/env bash
# Makes the worked examples of docs/drop-campaign.md, as a test house's loggers write them:
# three drops of one C-9 canopy with ballast payloads of different mass (drop-N), and a
# campaign of five drops of five canopies drawn from a known population (pop-N; its
# population fitted in "A campaign of different canopies"), and a drop logged from
# before its release (release-1; "From release, step by step").
# 1. icarus synth: each drop's record at its truth (testdata/README.md, "Drop campaign"):
#    the first campaign's shared canopy k_RC 135 ft, n 2.3, CDS_RC_scale 1.05; per drop the
#    payload mass scale and the logger clock's lag; white noise of each channel's sigma,
#    seed = the drop. The second campaign's canopies, masses and lags were drawn once from
#    k_RC ~ N(140 ft, 12 ft), n ~ N(2.2, 0.2), CDS_RC_scale ~ N(1.0, 0.05), m_P_scale ~
#    U(0.8, 1.2), lag ~ U(-0.05, 0.05) s, in that order per drop, by Python's random.seed(35)
#    and random.gauss / random.uniform, and are written out below.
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
# box_log RECORD_DIR LOG_FILE DATE CLOCK SHIFT_S [KNOCK_T DUPLICATE_T]: the record's
# telemetry in the box logger's own layout: clock time (the record's time + SHIFT_S after
# CLOCK on DATE), ';' and decimal comma, a Latin-1 units line, a temperature column; with
# KNOCK_T, +0.45 g on |f| at that record time (the strap snapping tight), with
# DUPLICATE_T that row written twice (a logger hiccup)
box_log() {
  local rec=$1 log=$2 date=$3 start=$4 shift_s=$5 knock=${6:--1e9} dup=${7:--1e9}
  {
    printf 'Zeit;Temp;a_abs;w_abs;p_alt\n'
    printf 'hh:mm:ss,zzz;\xb0C;g;\xb0/s;m\n'
    awk -F, -v start="$start" -v date="$date" -v shift_s="$shift_s" -v knock="$knock" -v dup="$dup" 'NR > 1 {
      split(start, hms, ":"); ms = (hms[1] * 3600 + hms[2] * 60 + hms[3]) * 1000 + int(($1 + shift_s) * 1000 + 0.5)
      clock = sprintf("%s %02d:%02d:%02d,%03d", date, int(ms / 3600000), int(ms / 60000) % 60, int(ms / 1000) % 60, ms % 1000)
      a = $2; if ($1 > knock - 0.001 && $1 < knock + 0.001) a = sprintf("%.12g", a + 0.45)
      w = $3; p = $4; gsub(/\./, ",", a); gsub(/\./, ",", w); gsub(/\./, ",", p)
      line = sprintf("%s;21,%d;%s;%s;%s", clock, NR % 10, a, w, p)
      print line
      if ($1 > dup - 0.001 && $1 < dup + 0.001) print line }' "$rec/telemetry.csv"
  } > "$log"
}
# value_of RECORD_DIR OBSERVATION: its value in record.yaml
value_of() { awk -v name="  $2:" '$0 == name { f = 1; next } f && /value:/ { print $2; exit }' "$1/record.yaml"; }

# drop FILE_STEM RECORD_ID SEED LAG CLOCK MASS K N CDS LABEL DESCRIPTION
drop() {
  local stem=$1 id=$2 seed=$3 off=$4 start=$5 m=$6 k=$7 n=$8 cds=$9 label=${10} description=${11}
  "$icarus" synth configs/cases/drop-test-c9.yaml --like testdata/specs/drop-c9-campaign.yaml --id "$stem" \
    --seed "$seed" --time-offset "$off" --set "k_RC=$k" --set "n=$n" --set "CDS_RC_scale=$cds" --set "m_P_scale=$m" \
    -o "$tmp/$stem" -q
  box_log "$tmp/$stem" "testdata/logs/$stem.csv" 2026-11-03 "$start" 0
  local peak descent
  peak=$(value_of "$tmp/$stem" opening_peak)
  descent=$(value_of "$tmp/$stem" descent_rate)
  cat > "testdata/logs/$stem-map.yaml" <<MAP
# How to read testdata/logs/$stem.csv, the box logger's file of $label (made by
# scripts/make-drop-campaign.sh; docs/drop-campaign.md). time_zero_s is line stretch
# as the film shows it (the log starts there); the logger clock's own lag is fitted.
schema: icarus-import/1
format: {separator: ';', decimal: ',', header_lines: 2, names_line: 1, units_line: 2, encoding: latin1}
time: {column: Zeit, format: clock}
record:
  id: $id
  kind: drop
  case: ../../configs/cases/drop-test-c9.yaml
  description: $description, imported from the box logger's file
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
  "$icarus" import "testdata/logs/$stem.csv" --map "testdata/logs/$stem-map.yaml" -o "testdata/records/$id"
}

# the first campaign: one C-9 canopy, three payloads
masses=(0.90 1.00 1.15)
offsets=(0.030 -0.020 0.045)
clocks=("10:15:02" "11:02:47" "13:40:10")
for i in 1 2 3; do
  drop "drop-$i" "drop-c9-campaign-$i" "$i" "${offsets[$((i - 1))]}" "${clocks[$((i - 1))]}" "${masses[$((i - 1))]}" \
    135 2.3 1.05 "drop $i" "Drop $i of the C-9 campaign"
done
# the second campaign: five canopies of one population (drawn as the header says)
# i   k_RC   n     CDS_RC_scale  m_P_scale  lag
pop=("1 120.9 2.10 0.998 0.91 0.047"
     "2 116.0 1.90 0.966 1.10 0.043"
     "3 138.3 2.39 0.986 1.10 -0.014"
     "4 124.4 2.23 0.998 1.09 -0.013"
     "5 157.8 2.25 1.035 0.93 -0.034")
pop_clocks=("09:05:00" "09:48:31" "10:30:12" "11:12:45" "12:01:09")
for row in "${pop[@]}"; do
  read -r i k n cds m off <<<"$row"
  drop "pop-$i" "drop-population-$i" "$((20 + i))" "$off" "${pop_clocks[$((i - 1))]}" "$m" "$k" "$n" "$cds" \
    "drop $i of the population campaign" "Drop $i of the population campaign, its own canopy"
done

# A drop logged from before its release (docs/drop-campaign.md, "From release, step by
# step"): the box logs 30 s hanging under the aircraft, the payload is released (record
# time zero of the synthetic record), the pack opens t_deploy later. Its truth:
# t_deploy 1.35 s, k_RC 128 ft, n 2.25, CDS_RC_scale 0.97; noise seed 41. The file has
# what a real box's has: a duplicated instant 25 s before the release (a logger hiccup,
# outside the window: dropped and listed), and a knock of +0.45 g 0.1 s after the
# release (the payload's strap snapping tight), which the release detection tolerates.
release_drop() {
  local stem=release-1 id=drop-c9-release-1 start="14:20:30"
  "$icarus" synth configs/cases/drop-test-c9-release.yaml --like testdata/specs/drop-c9-release-box.yaml --id "$stem" \
    --seed 41 --set t_deploy=1.35 --set k_RC=128 --set n=2.25 --set CDS_RC_scale=0.97 -o "$tmp/$stem" -q
  box_log "$tmp/$stem" "testdata/logs/$stem.csv" 2026-11-05 "$start" 30.0 0.1 -25.0
  local peak descent
  peak=$(value_of "$tmp/$stem" opening_peak)
  descent=$(value_of "$tmp/$stem" descent_rate)
  cat > "testdata/logs/$stem-map.yaml" <<MAP
# How to read testdata/logs/$stem.csv, the box logger's file of a drop logged from
# before its release (made by scripts/make-drop-campaign.sh; docs/drop-campaign.md, "From
# release, step by step"). Time zero is the release, found in the box's |f|: 1 g hanging
# under the aircraft, about 0.55 g of drag falling at 80 kt, so the threshold lies
# between them; the window keeps 1.5 s of the hang and 19.5 s after the release.
schema: icarus-import/1
format: {separator: ';', decimal: ',', header_lines: 2, names_line: 1, units_line: 2, encoding: latin1}
time: {column: Zeit, format: clock}
release: {channel: box_a, threshold_g: 0.75, onset_g: 0.8}
window_s: {from: release - 1.5, to: release + 19.5}
record:
  id: $id
  kind: drop
  case: ../../configs/cases/drop-test-c9-release.yaml
  description: A drop of the C-9 from release, imported from the box logger's file
channels:
  # the box's anti-alias filter (8 Hz, a first order) is part of its sensor model
  box_a: {column: a_abs, raw_unit: g, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05, lowpass_hz: 8}
  box_w: {column: w_abs, raw_unit: °/s, quantity: angular_rate, body: payload, axis: magnitude, unit: deg/s, sigma: 1.0}
  baro: {column: p_alt, raw_unit: m, quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5, lag_s: 0.4}
observations:
  # read off the 200 Hz peak logger, and the tracking
  opening_peak: {kind: peak, value: $peak, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.1, window_s: [0.0, 8.0], rate_hz: 200}
  descent_rate: {kind: mean, value: $descent, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1, window_s: [12.0, 18.0]}
MAP
  "$icarus" import "testdata/logs/$stem.csv" --map "testdata/logs/$stem-map.yaml" -o "testdata/records/$id"
}
release_drop
