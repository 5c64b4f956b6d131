# In-flight ejection: level flight at 400.0 KEAS, 12000.0 ft (row high-speed-mid-altitude).
schema: icarus-case/1
name: flight-400kt-12000ft
system: ../systems/seu3a.yaml
carrier:
  aircraft:
    speed_keas: 400.0
    altitude_ft: 12000.0
    flight_path_deg: 0.0
    heading_deg: 0.0
    bank_deg: 0.0
    angle_of_attack_deg: 4.0
    load_factor: {n_x: 0.0, n_y: 1.0, n_z: 0.0}
    roll_rate_deg_s: 0.0
end:
  time_s: 80.0
output:
  rate_hz: 200
