"""Sensor noise from static records: Allan deviation and the IEEE noise terms.

Random errors of inertial sensors from static records: overlapping Allan variance in
bounded memory (:mod:`~sinscli.noise.allan`), its EDF and intervals
(:mod:`~sinscli.noise.edf`), the IEEE Std 952 / 1293 noise terms with their uncertainty
(:mod:`~sinscli.noise.terms`, :mod:`~sinscli.noise.covariance`), static-stretch selection
(:mod:`~sinscli.noise.windows`), synthetic records with known terms
(:mod:`~sinscli.noise.synth`) and the ``sinscli noise`` pipeline
(:mod:`~sinscli.noise.analysis`).

Submodules are imported where used: importing this package loads nothing heavy.
"""
