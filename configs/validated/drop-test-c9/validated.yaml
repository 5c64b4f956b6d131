# A validated case (icarus accept; docs/fitting.md, "Validated cases"). Re-check it with
# `icarus rerun drop-test-c9`; run any case with it: `icarus sim CASE --params DIR`.
schema: icarus-validated/1
name: drop-test-c9
accepted:
  by: icarus developers (bundled example)
  at: 2026-12-16T11:39:00Z
  from_fit: out/fit-drop-test-c9
  program: icarus 0.1.0 (ee27481fe421); fit by icarus 0.1.0 (ee27481fe421)
parameters:
  - {label: k_RC, unit: ft, value: 134.97494619586499, std_error: 0.032916930679540643}
  - {label: n, unit: "-", value: 2.0012435180191357, std_error: 0.00092600900782840155}
  - {label: k_SRC, unit: lbf/ft, value: 429.87075536191003, std_error: 0.062068628895479691}
covariance:
  - [0.001083524325361684, -2.7320312129638941e-05, 0.00045865771048289415]
  - [-2.7320312129638941e-05, 8.5749268257934065e-07, -3.4004880570336214e-05]
  - [0.00045865771048289415, -3.4004880570336207e-05, 0.0038525146929647763]
criteria:
  rms_over_sigma: 1.5
  theil_u: 0.10000000000000001
  theil_u_min_snr: 20
  event_dt_sigma: 3
  observation_z: 3
