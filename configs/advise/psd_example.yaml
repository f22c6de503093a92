# A vibration spec given as the PSD of the body rate about x and y (deg^2/s^2/Hz):
# a narrow peak at 12 Hz (1 deg of coning) and one at 40 Hz (0.3 deg), nothing else.
# Each band of the grid becomes one coning component (sinscli/advise/environment.py).
psd:
  frequency_hz: [5, 11.5, 12, 12.5, 39.5, 40, 40.5, 60]
  x: [0, 0, 5685, 0, 0, 5685, 0, 0]
  y: [0, 0, 5685, 0, 0, 5685, 0, 0]
  units: deg^2/s^2/Hz
  epsilon_deg: 90
  bands: 3
budget_deg_h: 1.0e-2
rates_hz: [200, 400, 800, 1000, 2000, 4000]
