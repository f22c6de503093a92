# Thesis Fig. 7's question: θ_m = φ_m = 1°, ε = 90°, budget 1e-3 °/h (a precision laser
# gyro). At 60 Hz, which method and rate meet it? (`--frequency-limit SAKS3h4` gives the
# frequency up to which SAKS3h4 at each rate stays within it: 200 Hz is the thesis's rate.)
components:
  - {theta_deg: 1.0, phi_deg: 1.0, frequency_hz: 60.0, epsilon_deg: 90}
budget_deg_h: 1.0e-3
rates_hz: [200, 400, 800, 1000, 1600, 2000, 3200, 4000]
costs: costs.yaml
