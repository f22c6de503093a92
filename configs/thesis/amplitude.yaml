# Where the closed-form drift laws stop holding: the laws in sinscli/drift/laws.py are second
# order in the coning amplitude; this sweep runs the Fig. 5 grid at four amplitudes so that
# δ / δ_law shows the higher amplitude orders (tools/law_ratios.py prints it). Picard n = 2
# and n = 3 and SAKS4h4 are the methods whose second-order term is small enough for them to
# matter at 0.1 rad; SAKS3h4 and the two-sample stand-in are the contrast.
methods: [poisson-picard-s2n2, poisson-picard-s3n2, poisson-picard-s2n3, poisson-picard-s3n3,
          poisson-picard-s4n3, SAKS3h4, SAKS4h4, bortz-2sample]
amplitude: [0.001, 0.01, 0.03, 0.1]
epsilon_deg: [90]
omega: 1.0
mu: {min: 1.0e-2, max: 1.0, points: 21}
periods: 10
fit: {mu_min: 1.0e-2, mu_max: 0.1, floor: 1.0e-13}
