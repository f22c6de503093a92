# `sinscli noise` on the real Ferraris session (configs/real, a hand-held BMI160-class MEMS
# IMU, 102.4 Hz): the six static holds of 4-7 s pooled. Each hold has its own orientation,
# which the Allan variance does not see (second differences remove constants); pooling adds
# their degrees of freedom but not their length: τ stops at a fraction of the longest hold.
#
#   sinscli noise runs/ferraris_session.parquet -c configs/noise/ferraris_holds.yaml \
#       -o runs/ferraris_noise.yaml
sections: [x_p, x_a, y_p, y_a, z_p, z_a]
per_octave: 4
# the first point (τ = one sample) sits below the white-noise line: the sensor's digital
# low-pass filter; the terms are fitted from two samples up
fit_min_tau_s: 0.015
confidence: 0.683
