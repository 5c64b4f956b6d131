# The fit spec of this validated case, as run (from out/fit-drop-campaign); its record paths are relative to this folder.
schema: icarus-fit/1
name: drop-c9-campaign
tests:
  - record: ../../../testdata/records/drop-c9-campaign-1
  - record: ../../../testdata/records/drop-c9-campaign-2
  - record: ../../../testdata/records/drop-c9-campaign-3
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
