"""The Monte Carlo accuracy study of the calibration methods (thesis Fig. 1).

For each method (a schedule + its estimator) and each *case* — every stand factor alone,
every sensor factor alone, all of them together, and none (the adequacy check) — run
``runs`` simulations, vectorized over the runs:

1. true coefficients ``B, K`` of the triad (the config's sensor spec);
2. stand and sensor errors of the case (the others set to zero);
3. the method's positions (its schedule);
4. the true mean inputs of every position with the stand errors (closed form, see
   :mod:`sinscli.calibration.stand`) and the modelled (nominal) ones without;
5. the position means of the sensor outputs with the sensor errors, drawn directly
   (:func:`sinscli.sensors.models.averaged_output`: no per-sample loop);
6. (the averaging is step 5's closed form);
7. calibration by the method's estimator, all runs in one batched call;
8. the **method error** ``e_p = K-hat^-1 (U_p - B-hat) - x_p^nominal`` in each position used
   by the estimator: calibrated signals minus the modelled true projections.

Per run: mean, standard deviation, RMS and max |.| of ``e`` over positions and axes, and
the coefficient errors (bias, scale factors, cross-couplings against the sensor's true
``B, K``). Per method and case: the same statistics pooled over runs; totals as geometric
sums of the single-factor RMS values; the procedure time of each method.

The work is split into tasks (:func:`study_tasks`: a batch of runs of one method x case,
:func:`study_batch` runs one) that :func:`sinscli.distributed.execute` runs here or on Dask,
streaming each to the partial-results store (:func:`study_parts`); each batch replays its
case's random stream: the tables are the same, bit for bit, however split and run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from sinscli.calibration import tables  # noqa: F401  (registers the study-runs schema)
from sinscli.calibration.estimators import Design, Observations, get_method
from sinscli.calibration.names import TRIADS
from sinscli.calibration.schedules import SiteSpec, load_schedule
from sinscli.calibration.stand import STAND_FACTORS, StandSpec, actual_states, \
    draw_stand_errors, mean_inputs
from sinscli.calibration.study_format import format_table  # noqa: F401  (its home before)
from sinscli.config import load_config, spec, to_dict
from sinscli.errors import ConfigError
from sinscli.sensors.models import SENSOR_FACTORS, AccelSpec, GyroSpec, averaged_output

if TYPE_CHECKING:
    import pandas as pd

ALL_FACTORS = STAND_FACTORS + SENSOR_FACTORS
#: the sensor factors of the thesis's Tables 1 and 2 (their geometric sum is its "total")
THESIS_FACTORS = ("bias_instability", "scale_factor_instability", "noise")
#: unit of the method error (and of the bias and check errors) per triad
UNITS = {"accel": "m/s^2", "gyro": "rad/s"}


def runs_units(triad: str) -> dict[str, str]:
    """Unit of every column of the per-run table (schema ``calibration_study_runs``).

    Parameters
    ----------
    triad : ``"accel"`` (errors in m/s^2) or ``"gyro"`` (errors in rad/s).

    Returns
    -------
    dict
        Column -> unit; labels, run numbers, scale-factor and cross-coupling errors: ``"-"``.
    """
    e = UNITS[triad]
    return {"triad": "-", "method": "-", "factor": "-", "run": "-",
            **{c: e for c in ("err_mean", "err_std", "err_rms", "err_max")},
            **{f"bias_err_{a}": e for a in "xyz"},
            **{f"scale_err_{a}": "-" for a in "xyz"},
            "cross_err_rms": "-", "check_rms": e}


class StudyResult(NamedTuple):
    """What :func:`run_study` returns: ``runs, summary = run_study(...)``.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per Monte Carlo run (schema ``calibration_study_runs``).
    summary : dict
        The body of the ``calibration_study`` YAML artefact.
    """

    runs: pd.DataFrame
    summary: dict

    @property
    def units(self) -> dict[str, str]:
        """Unit of every column of :attr:`runs` (see :func:`runs_units`)."""
        return {c: runs_units(self.summary["triad"])[c] for c in self.runs.columns}


@dataclass(frozen=True)
class StudyMethod:
    schedule: str = spec(doc="schedule YAML, relative to the study config")
    method: str | None = None
    label: str | None = None
    overrides: dict = field(default_factory=dict)


@dataclass(frozen=True)
class StudyConfig:
    name: str
    triad: str = spec(choices=TRIADS)
    methods: tuple[StudyMethod, ...] = spec()
    runs: int = spec(200, ge=2, le=100000)
    description: str = ""
    site: SiteSpec | None = None
    sample_rate_hz: float | None = spec(None, gt=0.0)
    accel: AccelSpec | None = None
    gyro: GyroSpec | None = None
    stand: StandSpec = field(default_factory=StandSpec)
    factors: tuple[str, ...] = spec(ALL_FACTORS, choices=ALL_FACTORS)
    check_rate: float = spec(math.radians(30.0), unit="rad/s", gt=0.0,
                             doc="gyro input magnitude of the check directions")
    reference: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)

    def __post_init__(self):
        if getattr(self, self.triad) is None:
            raise ValueError(f"triad is {self.triad!r} but there is no {self.triad!r} sensor spec")
        if not self.methods:
            raise ValueError("'methods' is empty")


def load_study(path: Path | str, overrides: dict | None = None) -> StudyConfig:
    return load_config(path, StudyConfig, overrides)


@dataclass
class PreparedMethod:
    label: str
    method: str
    schedule: object
    design: Design
    estimate: object


def prepare_methods(cfg: StudyConfig, where: Path | str) -> list[PreparedMethod]:
    """Load every method's schedule with the study's site and sample rate."""
    base = Path(where).parent
    out = []
    for i, m in enumerate(cfg.methods):
        ov = dict(m.overrides)
        if cfg.site is not None:
            ov["site"] = to_dict(cfg.site)
        if cfg.sample_rate_hz is not None:
            ov["sample_rate_hz"] = cfg.sample_rate_hz
        ov["triads"] = [cfg.triad]
        path = base / m.schedule
        if not path.exists():
            raise ConfigError(f"{where}: methods[{i}].schedule: no such file {path}")
        sched = load_schedule(path, ov)
        name = m.method or sched.method
        method = get_method(name, f"{where}: methods[{i}]")
        if cfg.triad not in method.triads:
            raise ConfigError(f"{where}: methods[{i}]: method {name!r} does not calibrate the "
                              f"{cfg.triad} triad")
        design = Design.from_schedule(sched, where=f"{path}", method=name)
        out.append(PreparedMethod(m.label or name, name, sched, design, method.estimate))
    labels = [p.label for p in out]
    if len(set(labels)) != len(labels):
        raise ConfigError(f"{where}: method labels must be unique (give 'label')")
    return out


def cases(cfg: StudyConfig) -> list[str]:
    """Case names: ``none`` (adequacy), each factor alone, ``all``."""
    return ["none", *cfg.factors, "all"]


def _specs_for(cfg: StudyConfig, case: str):
    sensor = getattr(cfg, cfg.triad)
    s_case = case if case in SENSOR_FACTORS or case == "all" else None
    t_case = case if case in STAND_FACTORS or case == "all" else None
    return sensor.only(s_case), cfg.stand.only(t_case)


def check_directions() -> np.ndarray:
    """The 26 unit directions of a cube's faces, edges and corners, shape (26, 3)."""
    d = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
                  if (i, j, k) != (0, 0, 0)], dtype=float)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def run_case(pm: PreparedMethod, triad: str, sensor, stand: StandSpec, runs: int,
             rng: np.random.Generator, check_magnitude: float = 1.0) -> dict:
    """One method x one case, ``runs`` runs at once. Returns per-run arrays."""
    sched, design = pm.schedule, pm.design
    n_pos = len(design.names)
    t = design.duration_s
    errors = draw_stand_errors(stand, n_pos, rng, batch=(runs,))
    c0, rate, mount = actual_states(sched.c0, sched.rates, errors)
    f_true, w_true = mean_inputs(c0, rate, np.zeros(n_pos), t, mount[:, None],
                                 sched.f_ref, sched.w_ie_ref)
    x_true = f_true if triad == "accel" else w_true
    u = averaged_output(x_true, sensor, t, sched.spec.sample_rate_hz, rng,
                        specific_force=f_true)
    obs = Observations(names=design.names, duration_s=t, **{triad: u})
    est = getattr(pm.estimate(obs, design), triad)
    x_nom = design.f_nom if triad == "accel" else design.w_nom
    err = (est.calibrated(u) - x_nom)[:, est.used, :]                     # (R, P_used, 3)
    flat = err.reshape(runs, -1)
    k_true = sensor.matrix
    dk = est.matrix - k_true
    off = ~np.eye(3, dtype=bool)
    # check error: the estimated coefficients applied to error-free outputs of the true sensor
    # for inputs along 26 directions, against those inputs (IMU axes)
    x_chk = check_magnitude * check_directions()
    u_chk = sensor.bias_vector + x_chk @ k_true.T
    chk = est.calibrated(np.broadcast_to(u_chk, (runs,) + u_chk.shape)) - x_chk
    return {
        "err": err, "check": chk,
        "check_rms": np.sqrt((chk.reshape(runs, -1) ** 2).mean(axis=1)),
        "err_mean": flat.mean(axis=1), "err_std": flat.std(axis=1),
        "err_rms": np.sqrt((flat ** 2).mean(axis=1)), "err_max": np.abs(flat).max(axis=1),
        "bias_err": est.bias - sensor.bias_vector,
        "scale_err": np.diagonal(dk, axis1=-2, axis2=-1),
        "cross_err_rms": np.sqrt((dk[:, off] ** 2).mean(axis=1)),
    }


def _geometric(values) -> float:
    return float(math.sqrt(sum(v * v for v in values)))


#: the per-run arrays a batch task returns (:func:`study_batch`)
BATCH_KEYS = ("err", "check", "check_rms", "err_mean", "err_std", "err_rms", "err_max",
              "bias_err", "scale_err", "cross_err_rms")


def _positions_outermost(e: np.ndarray) -> np.ndarray:
    """The method error ``e`` (runs, P, 3) laid out in memory as :func:`run_case` makes it
    for a whole case — ``err[:, used, :]``, an advanced index, puts the positions
    outermost — so that its statistics add in the same order as the unsplit study's
    (numpy sums in memory order: another layout is a few ulps off)."""
    out = np.empty((e.shape[1], e.shape[0], e.shape[2])).transpose(1, 0, 2)
    out[...] = e
    return out


def study_tasks(cfg: StudyConfig, methods: list[PreparedMethod], batch: int | None = None):
    """The study's tasks: a batch of at most ``batch`` runs (None: all) of one method x
    case, in the order the unsplit study runs them (method, case, first run)."""
    from sinscli.distributed import Task
    from sinscli.distributed.seeding import split_runs

    return [Task(f"m{mi:03d}-c{ci:03d}-r{start:07d}",
                 f"{pm.label} {case} runs {start}-{stop - 1}", (mi, ci, start, stop),
                 cost=2.5e-6 * len(pm.design.names) * (stop - start))    # s: fitted, 2 cores
            for mi, pm in enumerate(methods) for ci, case in enumerate(cases(cfg))
            for start, stop in split_runs(cfg.runs, batch)]


def study_batch(shared, mi: int, ci: int, start: int, stop: int) -> dict:
    """One task: runs ``[start, stop)`` of method ``mi`` x case ``ci``, drawn from that
    case's child seed as the unsplit study draws them (see
    :mod:`sinscli.distributed.seeding`). ``shared = (cfg, methods, seeds)``."""
    from sinscli.distributed.seeding import ReplayedStream, generator

    cfg, methods, seeds = shared
    pm, names = methods[mi], cases(cfg)
    sensor, stand = _specs_for(cfg, names[ci])
    mag = pm.schedule.gravity_m_s2 if cfg.triad == "accel" else cfg.check_rate
    rng = ReplayedStream(generator(seeds[mi * len(names) + ci]), cfg.runs, start, stop)
    res = run_case(pm, cfg.triad, sensor, stand, stop - start, rng, mag)
    return {k: res[k] for k in BATCH_KEYS}


def study_parts(cfg: StudyConfig, where: Path | str, output: Path | str, seed: int,
                batch: int | None = None, resume: bool = False, force: bool = False):
    """The partial-results store of a study written to ``output`` (checked): its identity
    is the resolved config with every schedule it loads, the seed and the batch size."""
    from sinscli import __version__
    from sinscli.distributed import Parts
    from sinscli.distributed.store import parts_path

    schedules = [to_dict(pm.schedule.spec) for pm in prepare_methods(cfg, where)]
    parts = Parts(parts_path(output), {
        "command": "calibrate --study", "version": __version__, "seed": int(seed),
        "config": {"study": to_dict(cfg), "schedules": schedules},
        "split": f"--batch {batch}" if batch is not None and batch < cfg.runs else "none"},
        resume=resume, force=force)
    parts.check()
    return parts


def run_study(cfg: StudyConfig, where: Path | str, rng: np.random.Generator,
              progress=None, scheduler=None, parts=None, batch: int | None = None,
              report=None) -> StudyResult:
    """Run the whole study.

    Parameters
    ----------
    cfg : StudyConfig
    where : the config's path (schedules are relative to it)
    rng : numpy.random.Generator
        One child stream per (method, case), spawned in a fixed order.
    progress : ``progress(done, total, label)`` as each task finishes, or None.
    scheduler : None (this process) or a :class:`sinscli.distributed.Scheduler`.
    parts : a :func:`study_parts` store the finished tasks are streamed to, or None.
    batch : runs per task (None: all the runs of a method x case in one task).
    report : ``report(line)``: where the tasks ran and why.

    Returns
    -------
    StudyResult
        ``(runs, summary)``: the per-run table (schema ``calibration_study_runs``) and the
        body of the ``calibration_study`` YAML artefact; ``.units`` gives the table's
        column units. Both are the same, bit for bit, whatever ``scheduler`` and ``batch``.
    """
    import pandas as pd

    from sinscli.distributed import execute
    from sinscli.distributed.codecs import Arrays
    from sinscli.distributed.seeding import spawn_seeds

    methods = prepare_methods(cfg, where)
    names = cases(cfg)
    seeds = spawn_seeds(rng, len(methods) * len(names))
    tasks = study_tasks(cfg, methods, batch)
    done = execute(tasks, study_batch, (cfg, methods, seeds), Arrays, scheduler=scheduler,
                   parts=parts, progress=progress, report=report)
    batches: dict[tuple[int, int], list[dict]] = {}
    for task, res in zip(tasks, done):
        batches.setdefault(task.args[:2], []).append(res)
    triad = cfg.triad
    frames, summary_methods = [], {}
    for mi, pm in enumerate(methods):
        per_case = {}
        for ci, case in enumerate(names):
            res = {k: np.concatenate([b[k] for b in batches[(mi, ci)]]) for k in BATCH_KEYS}
            res["err"] = _positions_outermost(res["err"])
            e = res["err"]
            per_case[case] = {
                "mean": float(e.mean()), "std": float(e.std()),
                "rms": float(np.sqrt((e ** 2).mean())), "max": float(np.abs(e).max()),
                "check_rms": float(np.sqrt((res["check"] ** 2).mean())),
                "bias_err_rms": float(np.sqrt((res["bias_err"] ** 2).mean())),
                "scale_err_rms": float(np.sqrt((res["scale_err"] ** 2).mean())),
                "cross_err_rms": float(np.sqrt((res["cross_err_rms"] ** 2).mean())),
            }
            frame = pd.DataFrame({
                "triad": triad, "method": pm.label, "factor": case,
                "run": np.arange(cfg.runs, dtype=np.int64),
                "err_mean": res["err_mean"], "err_std": res["err_std"],
                "err_rms": res["err_rms"], "err_max": res["err_max"],
                **{f"bias_err_{a}": res["bias_err"][:, i] for i, a in enumerate("xyz")},
                **{f"scale_err_{a}": res["scale_err"][:, i] for i, a in enumerate("xyz")},
                "cross_err_rms": res["cross_err_rms"], "check_rms": res["check_rms"]})
            frames.append(frame)
        rms = {c: per_case[c]["rms"] for c in cfg.factors}
        # a total is given only when every factor it sums was simulated ("n/a" otherwise)
        totals = {
            "thesis_factors": (_geometric(rms[c] for c in THESIS_FACTORS)
                               if all(c in rms for c in THESIS_FACTORS) else "n/a"),
            "sensor": _geometric(rms[c] for c in SENSOR_FACTORS if c in rms),
            "stand": _geometric(rms[c] for c in STAND_FACTORS if c in rms),
            "all_factors": _geometric(rms.values()),
            "simulated_all": per_case["all"]["rms"],
        }
        chk = {c: per_case[c]["check_rms"] for c in cfg.factors}
        check_totals = {"sensor": _geometric(chk[c] for c in SENSOR_FACTORS if c in chk),
                        "stand": _geometric(chk[c] for c in STAND_FACTORS if c in chk),
                        "all_factors": _geometric(chk.values()),
                        "simulated_all": per_case["all"]["check_rms"]}
        summary_methods[pm.label] = {
            "method": pm.method, "schedule": pm.schedule.spec.name,
            "positions": len(pm.design.names),
            "procedure_time_s": pm.schedule.procedure_time_s(),
            "cases": per_case, "totals_rms": totals, "check_totals_rms": check_totals,
        }
    runs = pd.concat(frames, ignore_index=True)
    summary = {
        "study": cfg.name, "triad": triad, "runs": cfg.runs,
        "units": {"error": UNITS[triad], "scale_err": "-", "cross_err": "-",
                  "procedure_time_s": "s"},
        "method_error": "calibrated signals minus modelled true projections in each position "
                        "used by the estimator, x_hat = K_hat^-1 (U - B_hat) - x_nominal; "
                        "statistics over positions, axes and runs",
        "check_error": "the estimated coefficients applied to error-free outputs of the true "
                       "sensor for inputs of magnitude check_magnitude along 26 directions (cube "
                       "faces, edges, corners), minus those inputs, IMU axes: the accuracy of "
                       "the coefficients themselves, which the method error cannot see where a "
                       "method has no redundancy",
        "check_magnitude": (methods[0].schedule.gravity_m_s2 if triad == "accel"
                            else cfg.check_rate),
        "totals": "geometric sums of single-factor RMS values (thesis_factors: bias "
                  "instability, scale-factor instability, noise - the thesis's columns)",
        "cases": names, "methods": summary_methods,
        "reference": cfg.reference,
    }
    return StudyResult(runs, summary)
