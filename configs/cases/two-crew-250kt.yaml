# Two crew members ejected side by side in level flight at 250 KEAS, 10,000 ft (the
# conditions of flight-250kt-10000ft.yaml), ended 2 s after the pilot's full inflation.
schema: icarus-case/1
name: two-crew-250kt
system: ../systems/two-crew-seu3a.yaml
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
  event: pilot.full_inflation
  delay_s: 2.0
output:
  rate_hz: 200
