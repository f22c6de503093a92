"""What ``sinscli advise`` does, without the command line: the environment (from a YAML,
a recording, or both), the advice, and its verification by simulation."""

from __future__ import annotations

from dataclasses import replace

from sinscli.errors import UsageError


def resolve_environment(env_path=None, record=None, budget_deg_h=None, rates_hz=None,
                        max_components: int = 3):
    """(environment, estimates or None). ``record``: the components are estimated from it
    (they replace the YAML's); ``budget_deg_h``, ``rates_hz`` override the YAML's keys."""
    from sinscli.advise.environment import environment_from_dict, load_environment

    ests = None
    if env_path is not None:
        env = load_environment(env_path)
    else:
        if budget_deg_h is None or not rates_hz:
            raise UsageError("without --environment give --budget-deg-h and --rates-hz")
        if record is None:
            raise UsageError("give --environment ENV.yaml or --from-record REC.parquet")
        env = None
    if record is not None:
        from sinscli.advise.record import components_from_record

        comps, ests = components_from_record(record, max_components)
        raw = {"components": [{"theta": c.theta, "phi": c.phi, "frequency": c.frequency,
                               "epsilon": c.epsilon} for c in comps],
               "budget_deg_h": budget_deg_h if budget_deg_h is not None else env.budget_deg_h,
               "rates_hz": list(rates_hz or env.rates_hz)}
        if env is not None:
            raw.update({"methods": list(env.methods), "law_tolerance": env.law_tolerance})
            if env.costs is not None:
                raw["costs"] = env.costs
        if rates_hz:
            from sinscli.advise.environment import check_rates

            check_rates(comps, rates_hz, "option '--rates-hz' (components estimated from "
                        f"{record})")
        env = environment_from_dict(raw, f"{record} (estimated components)")
    else:
        from sinscli.advise.environment import DEG_H_PER_RAD_S

        if budget_deg_h is not None:
            env = replace(env, budget=budget_deg_h / DEG_H_PER_RAD_S)
        if rates_hz:
            from sinscli.advise.environment import check_rates

            check_rates(env.components, rates_hz, "option '--rates-hz'")
            env = replace(env, rates_hz=tuple(float(r) for r in rates_hz))
    return env, ests


def verify(adv, env, periods: int = 20) -> list[dict]:
    """The advised option (or, with none, the closest) simulated on the exact motion:
    [{label, rate_hz, predicted_deg_h, bound_deg_h, simulated_deg_h, stderr_deg_h}], the
    plain drift first and, if the advice is compensated, the compensated one."""
    from sinscli.advise.verify import simulate
    from sinscli.integrators import get_method

    row = adv.best if adv.best is not None else adv.closest
    m = get_method(row["method"])
    plain = adv.options[(adv.options["method"] == row["method"])
                        & (adv.options["rate_hz"] == row["rate_hz"])
                        & (~adv.options["compensated"])].iloc[0]
    out = []
    for r, comp in ((plain, False), (row, True)) if row["compensated"] else ((plain, False),):
        s = simulate(m, env.components, row["rate_hz"], compensated=comp, periods=periods)
        out.append({"method": m.name, "compensated": comp, "rate_hz": float(row["rate_hz"]),
                    "predicted_deg_h": float(r["drift_deg_h"]),
                    "bound_deg_h": float(r["bound_deg_h"]),
                    "simulated_deg_h": s["drift_deg_h"], "stderr_deg_h": s["stderr_deg_h"]})
    return out
