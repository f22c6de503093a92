"""The tasks of a coning sweep (:func:`sinscli.drift.sweep.run_sweep`), with their costs.

Two kinds, run by one task function (:func:`sinscli.drift.sweep.sweep_task`):

- a *point* (amplitude, ε, grid point) for all the methods: every method at a point
  integrates the same gyro record (:func:`sinscli.drift.measure.gyro_for` makes it once
  per kind and slices it); one task per method would make the record once per method
  and multiply the tasks. Kept in the partial-results store;
- a *law* (method, amplitude, ε): the method's drift law over the whole grid, which
  depends on the grid alone. Half of the all-methods sweep's work, so it is spread over
  the workers too; in this process the laws run in a thread beside the points (much of
  their time is in numpy and compiled code). Not kept in the store: a resumed sweep
  evaluates them again.

The costs are estimates in seconds of this process's time (fitted on the thesis sweeps,
2-core machine): what decides whether a local pool pays and how tasks are bundled.
"""

from __future__ import annotations

import numpy as np

#: seconds per method at a point, whatever its length (the result, the slope fit)
POINT_METHOD_S = 6e-4
#: seconds per gyro sample integrated (and simulated), per method
SAMPLE_S = 2.6e-7
#: seconds per μ of one method's law (evaluated to eighth order, exactly)
LAW_MU_S = 2.4e-3


def grid_mu(cfg) -> np.ndarray:
    """μ = ω h of the grid's points, as :func:`sinscli.drift.measure.coning_drift` forms it."""
    return np.array([float(w) * float(h) for w, h in cfg.points()])


def point_cost(cfg, methods, a: float, eps: float, w: float, h: float) -> float:
    """Estimated seconds of one point for ``methods``."""
    from sinscli.drift.measure import samples_needed, updates_for
    from sinscli.motion import ThesisConing

    period = ThesisConing(a, a, w, eps).period_s
    samples = 0
    for m in methods:
        n = updates_for(m, period, h, cfg.periods)
        samples += n if m.input == "analytic" else samples_needed(m, n)
    factor = 2.0 if cfg.compensation is not None else 1.0
    return factor * (POINT_METHOD_S * len(methods) + SAMPLE_S * samples)


def sweep_tasks(cfg):
    """The sweep's tasks: the points (ids ``p00000``…, in the order of the unsplit loop),
    then the laws (``l000``…) of the methods that have one."""
    from sinscli.distributed import Task
    from sinscli.drift.laws import has_law

    methods = cfg.method_list()
    cases = [(a, e, w, h) for a in cfg.amplitude for e in cfg.epsilon for (w, h) in cfg.points()]
    tasks = [Task(f"p{i:05d}", f"mu={w * h:.3g} amplitude={a:g} epsilon={e:.3g}",
                  ("point", float(a), float(e), float(w), float(h)),
                  cost=point_cost(cfg, methods, a, e, w, h))
             for i, (a, e, w, h) in enumerate(cases)]
    n_mu = len(cfg.points())
    laws = []
    for a in cfg.amplitude:
        for e in cfg.epsilon:
            for m in methods:
                key = ("law", m.name, float(a), float(e))
                if has_law(m) and key not in laws:
                    laws.append(key)
    tasks += [Task(f"l{i:03d}", f"law {name} amplitude={a:g} epsilon={e:.3g}",
                   (kind, name, a, e), cost=LAW_MU_S * n_mu, beside=True, keep=False)
              for i, (kind, name, a, e) in enumerate(laws)]
    return tasks


def law_results(cfg, tasks, results) -> dict:
    """``{(method, amplitude, ε): (μ, law, law2)}`` of the law tasks' results, as
    :func:`sinscli.drift.sweep.add_laws` takes them."""
    mu = grid_mu(cfg)
    out = {}
    for task, rows in zip(tasks, results):
        if task.args[0] == "law":
            _, name, a, e = task.args
            out[name, a, e] = (mu, np.array([r["law"] for r in rows], dtype=float),
                               np.array([r["law2"] for r in rows], dtype=float))
    return out
