# A drop logged from before its release (docs/drop-campaign.md, "From release, step by
# step"): testdata/records/drop-c9-release-1, imported from the box logger's file with
# the release found in its |f| (the record's time zero). Fitted from the nominal canopy
# and timer (t_deploy 1 s, k_RC 150 ft, n 2, scale 1): the pack's opening after the
# release, the filling distance, the drag-area exponent, the drag-area scale, and where
# the release lies between the box's samples (time_offset: the detection finds it within
# a sample, 0.05 s at 20 Hz; the barometer's fall and the hang fix it).
# The opening time's cost has a basin about 0.1 s wide (the snatch must line up with the
# record's), narrower than a timer's or a ripcord's uncertainty, so a scan of it over its
# bounds comes first (optimizer.scan); a local fit from 1 s alone ends in another basin.
schema: icarus-fit/1
name: drop-c9-release
tests:
  - record: ../../testdata/records/drop-c9-release-1
parameters:
  - {id: t_deploy, lower: 0.2, upper: 3, scale: 0.01}
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
  - {id: CDS_RC_scale, lower: 0.5, upper: 1.5, scale: 0.01}
  - {id: time_offset, lower: -0.05, upper: 0.05, scale: 0.001}
channels:
  default: {window_s: [-1.5, 19.5]}
  # |f| steps from 1 g to the fall's drag at the release: a sample just after it reads
  # the hang or the fall as time_offset moves by a microsecond, which no derivative
  # describes (its interval would come out 1e-7 s); the samples from 0.1 s on carry the
  # fall, the snatch and the opening
  box_a: {window_s: [0.1, 19.5]}
optimizer:
  method: levenberg_marquardt
  scan: {t_deploy: 57}      # every 0.05 s from 0.2 to 3 s, the others at their start
  threads: 2
