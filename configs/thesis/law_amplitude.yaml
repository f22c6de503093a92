# Where the two-term drift law (second + fourth order in the amplitude, sinscli/drift/
# laws_fourth.py) holds to 1 %: every method at nine amplitudes and three phases over the
# μ range of the tests (tests/test_drift_fourth.py); the report's table
# law_fourth_amplitude_range reads it. 20 periods, as the tests simulate.
methods: [all]
amplitude: [0.001, 0.003, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3]
epsilon_deg: [0, 45, 90]
omega: 1.0
mu: {min: 1.0e-2, max: 0.5, points: 15}
periods: 20
fit: {mu_min: 1.0e-2, mu_max: 0.1, floor: 1.0e-12}
