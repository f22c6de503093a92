"""Coning-drift sweeps over μ (or frequency at a fixed sample interval), method, phase
and amplitude, and the fits of thesis models (11)–(13)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sinscli.config import spec
from sinscli.drift.models import model11, model13, resolved
from sinscli.errors import ConfigError
from sinscli.io.schemas import Column, Schema, register_schema
from sinscli.motion.config import MAX_MU_RAD


@dataclass(frozen=True)
class MuGrid:
    min: float = spec(1e-3, gt=0.0, doc="smallest μ = ω h (rad)")
    max: float = spec(1.0, gt=0.0, le=MAX_MU_RAD, doc="largest μ (rad)")
    points: int = spec(61, ge=1, le=2001)


@dataclass(frozen=True)
class FrequencyGrid:
    h: float = spec(0.005, gt=0.0, doc="gyro sample interval (s)")
    min: float = spec(0.5, unit="rad/s", cyclic=True, gt=0.0, doc="lowest ω (rad/s)")
    max: float = spec(60 * 2 * math.pi, unit="rad/s", cyclic=True, gt=0.0)
    points: int = spec(60, ge=2, le=2001)


@dataclass(frozen=True)
class FitConfig:
    mu_min: float = spec(0.0, ge=0.0, doc="fit model (11) on μ ≥ mu_min")
    mu_max: float = spec(0.1, gt=0.0, doc="... and μ ≤ mu_max")
    floor: float = spec(1e-12, ge=0.0, doc="ignore |δ| below this (rounding floor)")


@dataclass(frozen=True)
class CompensationConfig:
    """Coning compensation beside the plain drift (:mod:`sinscli.drift.compensation`)."""

    model: str = spec("law", doc="'law' (the method's closed-form law) or a sweep-coning "
                                 "fits YAML (model 13)")
    window_s: float | None = spec(None, gt=0.0, doc="sliding window of the coning estimate "
                                                    "(s); none: the whole record")
    arw_deg_rth: float = spec(0.0, ge=0.0, doc="white gyro noise the estimator sees, as "
                                               "angle random walk (deg/sqrt(h))")
    quantization_arcsec: float = spec(0.0, ge=0.0, doc="gyro output pulse the estimator sees "
                                                       "(arcsec); 0: none")
    seed: int = spec(0, ge=0, doc="seed of that noise (mixed with the case's parameters)")


#: one case (method, amplitude, ε, grid point) simulates at most this many gyro samples
MAX_SAMPLES_PER_CASE = 2e7


@dataclass(frozen=True)
class SweepConfig:
    """A coning-drift sweep (see configs/thesis/*.yaml)."""

    methods: tuple[str, ...] = spec(("SAKS3h4",), doc="method names, or 'all'")
    amplitude: tuple[float, ...] = spec((0.1,), unit="rad", gt=0.0, le=math.pi / 4,
                                        doc="θ_m = φ_m (rad)")
    epsilon: tuple[float, ...] = spec((math.pi / 2,), unit="rad", ge=-2 * math.pi,
                                      le=2 * math.pi, doc="phase shift ε (rad)")
    omega: float = spec(1.0, unit="rad/s", cyclic=True, gt=0.0,
                        doc="oscillation rate for μ grids (rad/s)")
    mu: MuGrid | None = spec(None)
    frequency: FrequencyGrid | None = spec(None)
    periods: int = spec(10, ge=1, le=100000, doc="whole oscillation periods simulated")
    fit: FitConfig = spec(factory=FitConfig)
    compensation: CompensationConfig | None = spec(None)

    def __post_init__(self):
        from sinscli.integrators import REGISTRY, get_method

        for key in ("methods", "amplitude", "epsilon"):
            if not getattr(self, key):
                raise ConfigError(f"key {key!r} is empty")
        if (self.mu is None) == (self.frequency is None):
            raise ConfigError("give exactly one of keys 'mu' and 'frequency'")
        if self.frequency is not None and self.frequency.max * self.frequency.h > MAX_MU_RAD:
            raise ConfigError(f"keys 'frequency.max' and 'frequency.h' give μ = ω h = "
                              f"{self.frequency.max * self.frequency.h:.3g} rad; at most "
                              f"{MAX_MU_RAD:g} rad "
                              "(beyond it a method has under one update per half period)")
        mu_min = self.mu.min if self.mu is not None else self.frequency.min * self.frequency.h
        samples = self.periods * 2 * math.pi / mu_min
        if samples > MAX_SAMPLES_PER_CASE:
            raise ConfigError(f"keys 'periods' ({self.periods}) and the smallest μ "
                              f"({mu_min:.3g}) ask for {samples:.3g} gyro samples per case; "
                              f"the limit is {MAX_SAMPLES_PER_CASE:.0e}")
        if self.mu is not None and self.mu.min > self.mu.max:
            raise ConfigError("key 'mu.min' must not exceed 'mu.max'")
        if self.frequency is not None and self.frequency.min > self.frequency.max:
            raise ConfigError("key 'frequency.min' must not exceed 'frequency.max'")
        names = list(REGISTRY) if tuple(self.methods) == ("all",) else self.methods
        for name in names:
            try:
                get_method(name)
            except Exception:
                raise ConfigError(f"key 'methods': unknown method {name!r} "
                                  "(`sinscli methods` lists them)") from None

    def method_list(self):
        from sinscli.integrators import REGISTRY, get_method

        if tuple(self.methods) == ("all",):
            return [m for m in REGISTRY.values() if m.input != "analytic"] + \
                [m for m in REGISTRY.values() if m.input == "analytic"]
        return [get_method(n) for n in self.methods]

    def points(self):
        """(ω rad/s, h s) pairs of the grid."""
        if self.mu is not None:
            mus = np.geomspace(self.mu.min, self.mu.max, self.mu.points)
            return [(self.omega, mu / self.omega) for mu in mus]
        f = self.frequency
        return [(w, f.h) for w in np.linspace(f.min, f.max, f.points)]


def sweep_point(cfg: SweepConfig, a: float, eps: float, w: float, h: float) -> list[dict]:
    """One task of the sweep: a row of drift results per method at one point."""
    from sinscli.drift.measure import coning_drift, gyro_for, updates_for
    from sinscli.motion import ThesisConing

    motion = ThesisConing(a, a, w, eps)
    cache: dict = {}
    rows = []
    for m in cfg.method_list():
        data = gyro_for(m, motion, h, updates_for(m, motion.period_s, h, cfg.periods), cache)
        r = coning_drift(m, a, a, w, eps, h, cfg.periods, gyro=data)
        # delta_law, delta_law2: placeholders (keeping the columns' order), filled by
        # run_sweep over all the points of a (method, amplitude, ε) at once (add_laws)
        rows.append({"method": m.name, "equation": m.equation, "amplitude": a,
                     "epsilon": eps, "omega": w, "frequency_hz": w / (2 * np.pi), "h": h,
                     "mu": r.mu, "drift": r.drift, "drift_deg_h": np.degrees(r.drift) * 3600,
                     "drift_stderr": r.drift_stderr, "delta": r.delta,
                     "delta_law": float("nan"), "delta_law2": float("nan"),
                     "orthonormality": r.orthonormality,
                     "updates": r.updates})
        if cfg.compensation is not None:
            from sinscli.drift.compensation import compensated_drift

            rows[-1].update(compensated_drift(m, motion, h, data, cfg.compensation))
    return rows


def sweep_task(cfg: SweepConfig, kind: str, *args) -> list[dict]:
    """One task of :func:`sinscli.drift.sweep_tasks.sweep_tasks`: a point's rows
    (:func:`sweep_point`) or a law's rows ``{"law", "law2"}``, one per μ of the grid."""
    from sinscli.drift.sweep_tasks import grid_mu

    if kind == "point":
        return sweep_point(cfg, *args)
    name, a, e = args
    method = next(m for m in cfg.method_list() if m.name == name)
    law, law2 = _laws(method, grid_mu(cfg), e, a)
    return [{"law": x, "law2": y} for x, y in zip(law.tolist(), law2.tolist())]


def sweep_parts(cfg: SweepConfig, output, resume: bool = False, force: bool = False):
    """The partial-results store of a sweep written to ``output`` (checked: refused if it
    may not be used, see :class:`sinscli.distributed.Parts`)."""
    from sinscli import __version__
    from sinscli.config import to_dict
    from sinscli.distributed import Parts
    from sinscli.distributed.store import parts_path

    parts = Parts(parts_path(output), {"command": "sweep-coning", "version": __version__,
                                       "config": to_dict(cfg), "seed": None,
                                       "split": SPLIT},
                  resume=resume, force=force)
    parts.check()
    return parts


def run_sweep(cfg: SweepConfig, progress=None, scheduler=None, parts=None, report=None):
    """Every (method, amplitude, ε, grid point): a row of drift results (pandas).

    Parameters
    ----------
    cfg : the sweep.
    progress : ``progress(done, total, label)`` as each task (point or law) finishes.
    scheduler : None (this process) or a :class:`sinscli.distributed.Scheduler`.
    parts : a :func:`sweep_parts` store the finished tasks are streamed to (and read
        from, with ``resume``), or None.
    report : ``report(line)``: where the tasks ran and why (see
        :func:`sinscli.distributed.execute`).

    The table is the same, bit for bit, wherever and in whatever order the tasks ran.
    """
    import pandas as pd

    from sinscli.distributed import execute
    from sinscli.distributed.codecs import Rows
    from sinscli.drift.sweep_tasks import law_results, sweep_tasks

    tasks = sweep_tasks(cfg)
    results = execute(tasks, sweep_task, cfg, Rows, scheduler=scheduler, parts=parts,
                      progress=progress, report=report)
    points = [rows for t, rows in zip(tasks, results) if t.args[0] == "point"]
    df = pd.DataFrame([row for rows in points for row in rows])
    add_laws(df, cfg, law_results(cfg, tasks, results))
    return df


#: μ values per evaluation of the fourth-order law (bounds its arrays' size)
LAW_BLOCK = 64


def _laws(m, mu, eps, a, stop=None):
    """(δ to eighth order in the amplitudes, δ₂) of method ``m`` over the array ``mu``,
    in blocks of :data:`LAW_BLOCK`; None if ``stop`` is set on the way."""
    from sinscli.drift.law_table import law_terms

    law, law2 = np.empty(len(mu)), np.empty(len(mu))
    for block in np.array_split(np.arange(len(mu)), -(-len(mu) // LAW_BLOCK)):
        if stop is not None and stop.is_set():
            return None
        t = law_terms(m, mu[block], eps, a, a, exact=True)
        law2[block] = t["d2"]
        law[block] = t["d2"] + t["d4"] + t["d6"] + t["d8"]
    return law, law2


#: the split of a sweep into tasks, recorded in its partial-results store (the law tasks
#: are not kept there: a resumed sweep evaluates them again)
SPLIT = "one task per (amplitude, epsilon, point)"


def law_table(cfg: SweepConfig, stop=None) -> dict | None:
    """{(method, amplitude, ε): (μ, law to eighth order, second-order law)} over the sweep's grid
    (μ = ω h as :func:`sinscli.drift.measure.coning_drift` forms it), for the methods
    with a law; None if ``stop`` (a threading.Event) is set before it is done."""
    from sinscli.drift.laws import has_law

    mu = np.array([float(w) * float(h) for w, h in cfg.points()])
    out = {}
    for a in cfg.amplitude:
        for e in cfg.epsilon:
            for m in cfg.method_list():
                if not has_law(m) or (m.name, float(a), float(e)) in out:
                    continue
                laws = _laws(m, mu, float(e), float(a), stop)
                if laws is None:
                    return None
                out[m.name, float(a), float(e)] = (mu, *laws)
    return out


def add_laws(df, cfg: SweepConfig, table: dict | None = None) -> None:
    """Fill the columns ``delta_law`` (the law to eighth order in the amplitudes,
    :func:`sinscli.drift.law_table.delta_law_full`) and ``delta_law2`` (its second-order
    part alone, so that the sweep shows what the higher-order terms do) of a sweep table,
    in place: NaN for a method without a law.

    The law is evaluated once per (method, amplitude, ε) over all the μ of the sweep (in
    blocks of :data:`LAW_BLOCK`), not per point (the tabulated coefficient functions,
    interpolated; the direct evaluation outside their μ range costs mostly per call); ``table`` (:func:`law_table`) holds them computed beforehand, used where
    its μ are the rows'. Each μ's value is the same, bit for bit, as a call at that μ
    alone (the evaluation is elementwise over μ), so the table does not depend on how
    the points were split into tasks, run or resumed."""
    from sinscli.drift.laws import has_law

    if df.empty:
        return
    table = table or {}
    methods = {m.name: m for m in cfg.method_list()}
    mus = df["mu"].to_numpy(float)
    law = np.full(len(df), np.nan)
    law2 = np.full(len(df), np.nan)
    for (name, a, eps), idx in df.groupby(["method", "amplitude", "epsilon"],
                                          sort=False).indices.items():
        m = methods[name]
        if not has_law(m):
            continue
        known = table.get((name, float(a), float(eps)))
        if known is not None and np.array_equal(known[0], mus[idx]):
            law[idx], law2[idx] = known[1], known[2]
        else:
            law[idx], law2[idx] = _laws(m, mus[idx], float(eps), float(a))
    df["delta_law"] = law
    df["delta_law2"] = law2


#: rows of a coning-drift sweep (`sinscli sweep-coning`), one per method and grid point.
#: Version 3: ``delta_law`` is the law to eighth order in the amplitudes
#: (:func:`sinscli.drift.law_table.delta_law_full`) and ``delta_law2`` its second-order
#: part; in version 2 ``delta_law`` was the two-term law (second + fourth order), in
#: version 1 the second-order law alone (``delta_law2`` absent).
SWEEP = register_schema(Schema(
    name="coning_sweep",
    version=3,
    columns=(Column("method", ("-",), kind="str"), Column("equation", ("-",), kind="str"),
             Column("amplitude", ("rad",)), Column("epsilon", ("rad",)),
             Column("omega", ("rad/s",)), Column("frequency_hz", ("Hz",)), Column("h", ("s",)),
             Column("mu", ("rad",)), Column("drift", ("rad/s",)),
             Column("drift_deg_h", ("deg/h",)), Column("drift_stderr", ("rad/s",)),
             Column("delta", ("-",)), Column("delta_law", ("-",)),
             Column("delta_law2", ("-",), required=False),
             Column("orthonormality", ("-",)), Column("updates", ("-",), kind="int"),
             # with key 'compensation' (sweep-coning --coning-compensation)
             Column("drift_compensated", ("rad/s",), required=False),
             Column("drift_compensated_stderr", ("rad/s",), required=False),
             Column("delta_compensated", ("-",), required=False),
             Column("epsilon_estimated", ("rad",), required=False),
             Column("drift_predicted", ("rad/s",), required=False)),
    nan_ok=("delta_law", "delta_law2", "drift_compensated", "drift_compensated_stderr", "delta_compensated",
            "epsilon_estimated", "drift_predicted"),
))
SWEEP_UNITS = SWEEP.units()


def fit_models(df, fit: FitConfig) -> dict:
    """Per method (at each amplitude and ε): model (11)/(12) δ = k μ^N by log–log least
    squares on the fit range; then model (13) δ = k μ^N + g μ^{N+2} as the thesis builds
    it: N rounded to an integer and k kept from (11), g fitted to the residual (relative
    least squares) over every resolved point of the grid."""
    out = {}
    for (name, a, eps), g in df.groupby(["method", "amplitude", "epsilon"], sort=False):
        g = g.sort_values("mu")
        mu, d = g["mu"].to_numpy(), g["delta"].to_numpy()
        ok = resolved(d, g["drift"], g["drift_stderr"], fit.floor)
        sel = ok & (mu >= fit.mu_min) & (mu <= fit.mu_max)
        entry = {"method": name, "amplitude": float(a), "epsilon": float(eps),
                 "fit_range_mu": [float(fit.mu_min), float(fit.mu_max)],
                 "points_used": int(sel.sum())}
        if sel.sum() >= 2:
            sign = float(np.sign(np.median(d[sel])))
            x, y = np.log(mu[sel]), np.log(np.abs(d[sel]))
            N, logk = np.polyfit(x, y, 1)
            pred = N * x + logk
            entry.update({"N": float(N), "k": sign * float(np.exp(logk)),
                          "rms_log10_residual": float(np.sqrt(np.mean((y - pred) ** 2)) / np.log(10))})
            # model (13), the thesis's procedure: N (rounded) and k of model (11) kept,
            # g fitted by least squares to the relative residual over the whole grid
            Ni = int(round(N))
            k11 = entry["k"]
            if ok.sum() >= 3:
                m_all, d_all = mu[ok], d[ok]
                base = model11(m_all, k11, Ni)
                x13 = m_all ** (Ni + 2) / np.abs(d_all)
                g13 = float(np.dot(x13, (d_all - base) / np.abs(d_all)) / np.dot(x13, x13))
                rel = (model13(m_all, k11, Ni, g13) - d_all) / d_all
                rel11 = (base - d_all) / d_all
                entry["model13"] = {"N": Ni, "k": k11, "g": g13,
                                    "max_rel_residual": float(np.max(np.abs(rel))),
                                    "max_rel_residual_model11": float(np.max(np.abs(rel11))),
                                    "mu_range": [float(m_all.min()), float(m_all.max())]}
        else:
            entry["note"] = "fewer than 2 resolved points in the fit range"
        out.setdefault(name, []).append(entry)
    return out
