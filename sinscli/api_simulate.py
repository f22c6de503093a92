"""The Python API's simulations and sweeps (re-exported by :mod:`sinscli.api` and
``sinscli``): records with exact truth, calibration sessions, stand sessions and coning
sweeps, from the YAML configs the command line takes (or dicts of the same keys)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from sinscli.artefacts import Record
from sinscli.errors import ConfigError


def load_settings(cls, config=None, overrides: dict | None = None, given: dict | None = None):
    """A frozen config dataclass ``cls`` from ``config`` — an instance of ``cls``, a dict of
    its YAML keys, the path of a YAML file or None (the defaults) — with ``overrides``
    (nested dict of keys) and then ``given`` (the function's own keywords) over it.

    Raises
    ------
    ConfigError
        Naming the file (or ``options``) and the key at fault.
    """
    from sinscli.config import build, load_config, merge_overrides, to_dict

    extra = merge_overrides(overrides or {}, given or {})
    if isinstance(config, cls):
        if not extra:
            return config
        config = to_dict(config)
    if isinstance(config, dict):
        return build(cls, merge_overrides(config, extra), "options")
    if config is not None and not isinstance(config, (str, Path)):
        raise ConfigError(f"expected a {cls.__name__}, a dict or a YAML path, got "
                          f"{type(config).__name__}", option="config")
    return load_config(config, cls, extra)


def _where(config) -> str | None:
    return str(config) if isinstance(config, (str, Path)) else None


def _seed(seed: int | None) -> tuple:
    """(generator, seed): PCG64 seeded with ``seed`` (fresh 32-bit entropy when None)."""
    import numpy as np

    if seed is None:
        seed = int(np.random.SeedSequence().entropy % 2**32)
    return np.random.default_rng(seed), int(seed)


def simulate_motion(config=None, *, overrides: dict | None = None,
                    name: str | None = None) -> Record:
    """An exact IMU record of a reference motion (coning, cone, rotation, fixed base).

    Parameters
    ----------
    config : dict, YAML path (``configs/thesis/fig4.yaml``) or ``SimulationConfig``.
    overrides : nested dict of keys over ``config`` (``{"gyro_kind": "increment"}``).
    name : the config's name in messages [default: its path].

    Returns
    -------
    Record
        Ideal gyro outputs (rad/s or rad), specific force (m/s²) and the truth attitude
        (``truth_q0..3``; the start in metadata ``truth_initial_q``); nothing random.
    """
    from sinscli.config import to_dict
    from sinscli.motion.config import SimulationConfig, simulate_record

    cfg = load_settings(SimulationConfig, config, overrides)
    df, units, meta = simulate_record(cfg, name or _where(config) or "simulate motion")
    meta.update({"command": "sinscli.api.simulate_motion", "config": to_dict(cfg)})
    return Record(df, {**meta, "units": units})


@dataclass
class CalibrationSession:
    """A simulated calibration session: the IMU record (labelled by position) and the
    stand's states (commanded and actual orientation, nominal and true inputs)."""

    record: Record
    stand_states: object          # pandas DataFrame, schema calibration_stand_states
    stand_units: dict
    schedule: object              # sinscli.calibration.schedules.Schedule
    seed: int


def simulate_calibration(config, *, seed: int | None = None, overrides: dict | None = None,
                         name: str | None = None) -> CalibrationSession:
    """A calibration session on a stand, sample by sample, from a schedule.

    Parameters
    ----------
    config : schedule YAML path (``configs/calibration/spatial.yaml``), dict or
        ``ScheduleSpec``: positions, site, sensor model, stand errors.
    seed : seed of the random generator (numpy PCG64); recorded as metadata ``seed``.
    overrides : nested dict of keys over ``config`` (``{"sample_rate_hz": 5}``).
    name : the config's name in messages [default: its path].

    Returns
    -------
    CalibrationSession
        ``record``: raw outputs per sample (units of the sensor model), ``section`` labels,
        the schedule and the truth in the metadata — what :func:`sinscli.calibrate` takes.
    """
    from sinscli.calibration.schedules import ScheduleSpec
    from sinscli.calibration.session import simulate_session

    spec = load_settings(ScheduleSpec, config, overrides)
    rng, seed = _seed(seed)
    sim = simulate_session(spec, rng, name or _where(config) or "schedule")
    rec = Record(sim.data, {**sim.meta, "seed": seed, "units": sim.units})
    return CalibrationSession(rec, sim.stand_states, sim.stand_units, sim.schedule, seed)


def simulate_stand(config, *, seed: int | None = None, overrides: dict | None = None) -> Record:
    """A stand session at a site on the Earth: fixed base, rotations and coning segments
    through the sensor models, gyros sensing the Earth's rate; the truth relative to ENU.

    Parameters
    ----------
    config : YAML path (``configs/thesis/ch5_fixed_base.yaml``), dict or
        ``StandSessionConfig``. seed : random generator seed (metadata ``seed``).
    overrides : nested dict of keys over ``config``.

    Returns
    -------
    Record
        Gyro increments or rates, accelerometer specific force or velocity increments,
        ``truth_q0..3``; metadata ``latitude_rad``, ``stand_session`` (the sensors).
    """
    from sinscli.config import to_dict
    from sinscli.motion.stand import StandSessionConfig, simulate_stand as _stand

    cfg = load_settings(StandSessionConfig, config, overrides)
    rng, seed = _seed(seed)
    df, units, meta = _stand(cfg, rng)
    meta.update({"command": "sinscli.api.simulate_stand", "config_file": _where(config),
                 "config": to_dict(cfg), "seed": seed})
    return Record(df, {**meta, "units": units})


def sweep_coning(config=None, *, methods=None, overrides: dict | None = None,
                 coning_compensation: str | None = None, scheduler=None, progress=None):
    """A coning-drift sweep over μ (or frequency), methods, amplitudes and phases, with the
    fits of the thesis's drift models (11)–(13).

    Parameters
    ----------
    config : YAML path (``configs/thesis/fig5.yaml``), dict or ``SweepConfig``.
    methods : method names overriding the config's ``methods``.
    overrides : nested dict of keys (``{"mu": {"points": 21}}``).
    coning_compensation : ``"law"`` or a fits YAML: also the drift left after compensation.
    scheduler : None (this process) or a :class:`sinscli.distributed.Scheduler`.
    progress : ``progress(done, total, label)`` called as each grid point finishes.

    Returns
    -------
    df : pandas.DataFrame, one row per case (schema ``coning_sweep``: method, μ, drift
        rad/s, δ, the closed-form laws).
    fits : dict, the model fits per method (the ``coning_fits`` YAML's ``fits``).
    """
    import math

    from sinscli.config import merge
    from sinscli.drift.sweep import CompensationConfig, SweepConfig, fit_models, run_sweep
    from sinscli.memory import require_memory, sweep_bytes

    ov = merge(overrides or {}, {"methods": list(methods)}) if methods else overrides
    cfg = load_settings(SweepConfig, config, ov)
    if coning_compensation is not None:
        cfg = dataclasses.replace(cfg, compensation=dataclasses.replace(
            cfg.compensation or CompensationConfig(), model=str(coning_compensation)))
    mu_min = cfg.mu.min if cfg.mu is not None else cfg.frequency.min * cfg.frequency.h
    samples = cfg.periods * 2 * math.pi / mu_min
    require_memory(sweep_bytes(samples), f"{_where(config) or 'sweep'}: {samples:.3g} gyro "
                   f"samples in the largest case", "raise the smallest μ or lower 'periods'")
    df = run_sweep(cfg, progress=progress, scheduler=scheduler)
    return df, fit_models(df, cfg.fit)
