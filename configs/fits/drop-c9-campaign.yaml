# The worked example of docs/drop-campaign.md: a joint fit of three drops of one C-9
# canopy (testdata/records/drop-c9-campaign-N, imported from the box logger's files of
# testdata/logs/ by icarus import). Shared: the canopy's filling distance k_RC, its
# drag-area exponent n and its drag-area scale CDS_RC_scale. Per drop: the ballast's
# mass scale m_P_scale (the payloads differ and were not weighed to better than 20 %)
# and the logger clock's lag. Data: the box's |f| and |omega| at 20 Hz, the baro with
# its 0.4 s lag, the 200 Hz logger's opening peak and the tracked descent rate.
# Started at the canopy's nominal values (k_RC 150, n 2, scale 1) and nominal masses.
# Truth (testdata/README.md): k_RC 135, n 2.3, CDS_RC_scale 1.05; m_P_scale 0.90, 1.00,
# 1.15; lags 0.030, -0.020, 0.045 s.
schema: icarus-fit/1
name: drop-c9-campaign
tests:
  - record: ../../testdata/records/drop-c9-campaign-1
  - record: ../../testdata/records/drop-c9-campaign-2
  - record: ../../testdata/records/drop-c9-campaign-3
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: CDS_RC_scale, lower: 0.5, upper: 1.5, scale: 0.01}
  - {id: m_P_scale, per_test: true, lower: 0.5, upper: 2.0, scale: 0.01}
  - {id: time_offset, initial: 0.0, lower: -0.2, upper: 0.2, scale: 0.001}
channels:
  default: {window_s: [0.0, 20.0]}
optimizer:
  method: levenberg_marquardt
  max_iterations: 60
  # six seeded starts: since a payload at line stretch trails its lines (docs P-9) its
  # opening peak is sharp, and at 20 Hz the clock lags' cost has local minima (from one
  # start at lag 0, drops 1 and 3 kept lag 0 and s^2 was 6.6; with six, every truth
  # within its interval, s^2 1.03)
  multistart: 6
