# The settings of `sinscli noise` with their defaults (every key may be left out).
#
#   sinscli noise RECORD -c configs/noise/allan.yaml -o noise.yaml
sensors: [gyro, accel]          # triads analysed
terms: [quantization, white, bias_instability, rate_random_walk, rate_ramp]
per_octave: 4                   # τ points per factor of two (1 = octaves)
resolution: 64                  # L: τ >= 2L samples use the decimated overlapping sum; null = full overlap
confidence: 0.683               # coverage of every interval (0.683 = "1 sigma", 0.95 ...)
fit_max_fraction: 0.25          # terms are fitted on τ up to this fraction of the longest stretch
fit_min_tau_s: null             # ... and from this τ (s) up (null: the sample interval)
tau_max_s: null                 # largest τ computed (null: half the longest stretch)
window: null                    # [start, end] s of the record's time stamps
sections: []                    # section labels to pool (calibration sessions)
detect: false                   # analyse the longest static stretch the detector finds
block_s: 0.5                    # detector block length, s
static_factor: 3.0              # detector: how much noisier than the stillest blocks a block may be
