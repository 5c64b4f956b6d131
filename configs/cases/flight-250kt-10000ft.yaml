# In-flight ejection: level flight at 250 KEAS, 10,000 ft, 4 deg angle of attack.
schema: icarus-case/1
name: flight-250kt-10000ft
system: ../systems/seu3a.yaml
carrier:
  aircraft:
    speed_keas: 250.0
    altitude_ft: 10000.0
    flight_path_deg: 0.0
    heading_deg: 0.0
    bank_deg: 0.0
    angle_of_attack_deg: 4.0
    load_factor: {n_x: 0.0, n_y: 1.0, n_z: 0.0}
    roll_rate_deg_s: 0.0
end:
  time_s: 60.0
output:
  rate_hz: 200
