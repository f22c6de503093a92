"""Engineers' units of the noise terms, and the terms in the form the sensor configs take.

SI inside (rate unit ``u`` = rad/s for gyros, m/s² for accelerometers); at the edges the
units data sheets quote (IEEE Std 952-1997 Annex C; IEEE Std 1293-1998 Annex D):

=================  ===========================  ===========================
term               gyro                         accelerometer
=================  ===========================  ===========================
white              ARW, °/√h                    VRW, m/s/√h
bias instability   °/h                          µg
rate random walk   °/h/√h                       µg/√h
quantization       Q, arcsec (angle)            Q, m/s (velocity)
rate ramp          °/h²                         µg/h
Allan deviation    °/h                          µg
=================  ===========================  ===========================

Config form. The sensor specs of the simulation and the calibration study
(:class:`sinscli.sensors.GyroSpec`, :class:`~sinscli.sensors.AccelSpec`, config keys with
unit suffixes, :mod:`sinscli.config`) take one value per triad: the white-noise density
(``noise_density_deg_rth``, ``noise_density_m_s_rth`` — the same N, since those specs use
the two-sided density), the bias instability (``bias_instability_deg_h``,
``bias_instability_ug``: the specs read it as the standard deviation of the bias from one
calibration position to the next, which data sheets and this project's configs fill with
the Allan bias instability), and a pulse weight ``q = √12 Q`` (``quantization_increment``
in arcsec or m/s). Rate random walk and rate ramp have no field there.
"""

from __future__ import annotations

import math

from sinscli.units import STANDARD_GRAVITY_M_S2

_DEG = 180.0 / math.pi
_UG = 1e-6 * STANDARD_GRAVITY_M_S2

#: sensor -> term -> (name engineers use, unit, factor SI -> unit)
UNITS: dict[str, dict[str, tuple[str, str, float]]] = {
    "gyro": {
        "white": ("angle_random_walk", "deg/sqrt(h)", _DEG * 60.0),
        "bias_instability": ("bias_instability", "deg/h", _DEG * 3600.0),
        "rate_random_walk": ("rate_random_walk", "deg/h/sqrt(h)", _DEG * 3600.0 ** 1.5),
        "quantization": ("quantization", "arcsec", _DEG * 3600.0),
        "rate_ramp": ("rate_ramp", "deg/h^2", _DEG * 3600.0 ** 2),
        "adev": ("allan_deviation", "deg/h", _DEG * 3600.0),
    },
    "accel": {
        "white": ("velocity_random_walk", "m/s/sqrt(h)", 60.0),
        "bias_instability": ("bias_instability", "ug", 1.0 / _UG),
        "rate_random_walk": ("rate_random_walk", "ug/sqrt(h)", 60.0 / _UG),
        "quantization": ("quantization", "m/s", 1.0),
        "rate_ramp": ("rate_ramp", "ug/h", 3600.0 / _UG),
        "adev": ("allan_deviation", "ug", 1.0 / _UG),
    },
}

#: SI unit of the rate of each sensor (Allan deviation columns)
SI_RATE = {"gyro": "rad/s", "accel": "m/s^2"}

#: sensor -> term -> (config key, factor SI -> key's unit)
CONFIG_KEYS: dict[str, dict[str, tuple[str, float]]] = {
    "gyro": {"white": ("noise_density_deg_rth", _DEG * 60.0),
             "bias_instability": ("bias_instability_deg_h", _DEG * 3600.0),
             "quantization": ("quantization_increment_arcsec", math.sqrt(12.0) * _DEG * 3600.0)},
    "accel": {"white": ("noise_density_m_s_rth", 60.0),
              "bias_instability": ("bias_instability_ug", 1.0 / _UG),
              "quantization": ("quantization_increment", math.sqrt(12.0))},
}


def engineering(sensor: str, term: str, value_si: float) -> float:
    """``value_si`` of ``term`` in the unit of :data:`UNITS`."""
    return value_si * UNITS[sensor][term][2]


def sensor_config(identified: dict[str, dict[str, dict]]) -> dict:
    """The identified terms as sensor-spec keys, one value per triad.

    Parameters
    ----------
    identified : sensor -> axis -> term -> {"value": SI, "resolved": bool}.

    Returns
    -------
    dict
        ``{"gyro": {key: value}, "accel": {...}, "set": ["gyro.key=value", ...],
        "not_modelled": {...}, "note": ...}``: for each term the worst (largest) resolved
        axis; unresolved terms are left out (the spec's default, zero, stays).
    """
    out: dict = {}
    sets, skipped = [], {}
    for sensor, axes in identified.items():
        keys = {}
        for term, (key, factor) in CONFIG_KEYS[sensor].items():
            vals = [a[term]["value"] for a in axes.values() if a.get(term, {}).get("resolved")]
            if vals:
                keys[key] = float(f"{max(vals) * factor:.4g}")
                sets.append(f"{sensor}.{key}={keys[key]}")
        if keys:
            out[sensor] = keys
        rest = sorted({t for a in axes.values() for t, v in a.items()
                       if t not in CONFIG_KEYS[sensor] and v.get("resolved")})
        if rest:
            skipped[sensor] = rest
    out["set"] = sets
    if skipped:
        out["not_modelled"] = skipped
    out["note"] = ("worst resolved axis per triad; pass with --set to `sinscli simulate "
                   "calibration` or `calibrate --study` (a quantization_increment replaces a "
                   "quantization_sample of the config, which must then be removed)")
    return out
