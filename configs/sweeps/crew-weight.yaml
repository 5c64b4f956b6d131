# The occupant's weight (docs/formulation.md P-16; docs/envelope.md): the bundled validated
# seat at 150, 300 and 450 KEAS, 1,000 ft, with a crewman of 140-245 lb (with gear; the
# seat system file's is 230). The catapult is the file's whatever the weight, so the
# light crewman takes the larger DRI: the row to read against the 18 limit.
schema: icarus-sweep/1
name: crew-weight
case: ../cases/flight-300kt-5000ft.yaml
params: ../validated/seu3a-escape
axes:
  speed_keas: [150, 300, 450]
  altitude_ft: [1000]
  crew_weight_lbf: [140, 170, 200, 230, 245]
end_time_s: 12
end_after_full_inflation_s: 1   # TR-3098's sequence ends at full inflation; every figure but the descent rate is settled by then
