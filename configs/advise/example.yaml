# A vehicle-mounted IMU: a strong 1° coning at 12 Hz (engine mount) and a weak
# 0.1°/0.05° one at 85 Hz (structure), budget 0.01 °/h, the rates the gyro offers.
components:
  - {theta_deg: 1.0, phi_deg: 1.0, frequency_hz: 12.0, epsilon_deg: 90}
  - {theta_deg: 0.1, phi_deg: 0.05, frequency_hz: 85.0, epsilon_deg: 40}
budget_deg_h: 1.0e-2
rates_hz: [100, 200, 400, 500, 800, 1000, 1600, 2000, 3200, 4000]
costs: costs.yaml
