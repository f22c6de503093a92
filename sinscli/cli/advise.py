"""`sinscli advise`: the method and gyro rate that meet a drift budget, from the laws."""

from __future__ import annotations

import math
from pathlib import Path

import click

from sinscli.cli.options import say
from sinscli.cli.options import PARQUET, YAML
from sinscli.cli.options import OutputFile, force_option, quiet_option


def _rates(ctx, param, value):
    if value is None:
        return None
    try:
        rates = tuple(float(v) for v in value.split(",") if v.strip())
    except ValueError:
        raise click.BadParameter(f"{value!r}: expected Hz values separated by commas") from None
    if not rates or not all(math.isfinite(r) and r > 0 for r in rates):
        raise click.BadParameter(f"{value!r}: expected positive, finite Hz values")
    return rates


def _budget(ctx, param, value):
    if value is not None and not (math.isfinite(value) and value > 0):
        raise click.BadParameter(f"{value:g}: a budget is a positive, finite deg/h")
    return value


@click.command(name="advise")
@click.option("-e", "--environment", type=click.Path(dir_okay=False, path_type=Path),
              help="Environment YAML: coning components, budget_deg_h, rates_hz "
                   "(configs/advise/example.yaml).")
@click.option("--from-record", "record", type=click.Path(dir_okay=False, path_type=Path),
              help="IMU Parquet: estimate the coning components from its gyros (they "
                   "replace the environment's).")
@click.option("--budget-deg-h", type=float, callback=_budget, default=None,
              help="Drift budget (deg/h).")
@click.option("--rates-hz", callback=_rates, default=None, metavar="R1,R2,...",
              help="Candidate gyro sample rates (Hz).")
@click.option("--costs", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Cost table (`make bench` writes runs/bench/costs.yaml) "
                   "[default: the environment's 'costs', else configs/advise/costs.yaml].")
@click.option("--no-compensation", is_flag=True, help="Leave out the coning compensation.")
@click.option("-o", "--output", type=OutputFile(YAML, "an advice YAML"), default=None,
              help="YAML of the advice.")
@click.option("--table", "table", type=OutputFile(PARQUET, "the options Parquet"), default=None,
              help="Parquet of every option (method x rate x compensation).")
@click.option("--figure", type=OutputFile((".png", ".svg", ".pdf"), "a figure"), default=None,
              help="Figure of cost against drift (.png, .svg or .pdf).")
@click.option("--rows", type=click.IntRange(0), default=None,
              help="Print the cheapest N options meeting the budget besides the Pareto front.")
@click.option("--verify", is_flag=True,
              help="Simulate the advised method on the environment's exact motion.")
@click.option("--frequency-limit", "limit_method", default=None, metavar="METHOD",
              help="Also print, per rate, the highest frequency up to which METHOD keeps a "
                   "component shaped as the dominant one within the budget.")
@force_option
@quiet_option
def advise(environment, record, budget_deg_h, rates_hz, costs, no_compensation, output,
           table, figure, rows, verify, limit_method, force, quiet):
    """Predict every method's coning drift at every candidate rate from the closed-form
    laws, with and without the thesis's compensation, cost it from a benchmark table,
    and advise the cheapest option within the budget.

    \b
    Example:
      sinscli advise -e configs/advise/example.yaml
      sinscli advise -e configs/advise/fig7.yaml --verify --frequency-limit SAKS3h4
      sinscli advise -e configs/advise/example.yaml --figure runs/advise.png --force
    """
    from sinscli.advise.advice import advise as run
    from sinscli.advise.costs import load_costs
    from sinscli.advise.environment import MAX_MU
    from sinscli.advise.report import advice_line, body, table_text, write_parquet
    from sinscli.advise.session import resolve_environment
    from sinscli.cli.options import summary
    from sinscli.cli.outputs import prepare_outputs
    from sinscli.io import atomic_set, write_yaml_artefact

    said: list[str] = []

    def echo(text):                    # said once the files are written (or none is)
        said.append(text)

    prepare_outputs([output, table, figure], [environment, record, costs], force)
    env, ests = resolve_environment(environment, record, budget_deg_h, rates_hz)
    if costs is None and env.costs is not None:     # the environment's table is an input
        prepare_outputs([output, table, figure], [env.costs], force)
    if limit_method:
        from sinscli.advise.checks import method_list

        method_list([limit_method], "option '--frequency-limit'")
    cost = load_costs(costs or env.costs, None if costs else environment)
    adv = run(env, cost, compensation=not no_compensation)
    if ests is not None:
        for i, e in enumerate(ests):
            state = "component" if e.coning else "stop"
            echo(f"record pass {i + 1}: {state}: {e.omega / 6.283185307179586:.5g} Hz, "
                       f"theta {e.theta_m:.4g} rad, phi {e.phi_m:.4g} rad, eps "
                       f"{e.epsilon:.4g} rad, r2 {e.r2:.4g} ({e.reason})")
    if env.psd is not None:
        echo("PSD bands as components: " + "; ".join(
            f"{c.frequency_hz:.4g} Hz {math.degrees(c.theta):.3g}°/{math.degrees(c.phi):.3g}°"
            for c in env.components))
    n_rates = adv.options["rate_hz"].nunique()
    echo(f"budget {env.budget_deg_h:.3g} deg/h, {len(env.components)} component(s), "
         f"{adv.options['method'].nunique()} methods x {n_rates} rates; costs: {cost.source}")
    if adv.dropped_hz:
        echo("left out: " + ", ".join(f"{r:g}" for r in adv.dropped_hz)
             + f" Hz (μ = ω h > {MAX_MU:g} rad for the fastest component)")
    if adv.uncosted:
        echo(f"never advised, not in the cost table: {', '.join(adv.uncosted)}")
    echo("Pareto front (cost against drift bound):")
    echo(table_text(adv.pareto))
    if rows:
        meets = adv.options[adv.options["meets"]].sort_values("core_pct")
        echo(f"cheapest {rows} meeting the budget:")
        echo(table_text(meets, rows))
    echo(advice_line(adv))
    if limit_method:
        from sinscli.advise.advice import frequency_limit
        from sinscli.integrators import get_method

        m = get_method(limit_method)
        c = env.components[adv.dominant]
        for r in env.rates_hz:
            f = frequency_limit(m, c, r, env.budget_deg_h, env.law_tolerance)
            head = f"frequency limit: {limit_method} at {r:g} Hz"
            if not math.isfinite(f):
                echo(f"{head} exceeds {env.budget_deg_h:.3g} deg/h already at 0.01 Hz")
            elif f >= r / (2 * math.pi) * (1 - 1e-9):
                echo(f"{head} stays within {env.budget_deg_h:.3g} deg/h up to μ = 1 "
                     f"({f:.4g} Hz), the laws' checked range")
            else:
                echo(f"{head} stays within {env.budget_deg_h:.3g} deg/h up to {f:.4g} Hz")
    checks = None
    if verify:
        from sinscli.advise.session import verify as check

        checks = check(adv, env)
        for c in checks:
            sim, bound = c["simulated_deg_h"], c["bound_deg_h"]
            # a compensated prediction of one component is 0: the bound is what is judged
            rel = (f"{sim / c['predicted_deg_h'] - 1:+.2%}" if c["predicted_deg_h"]
                   else "prediction 0")
            verdict = "within the budget" if abs(sim) <= env.budget_deg_h else \
                "OVER THE BUDGET"
            echo(f"verify {c['method']}{' + compensation' if c['compensated'] else ''} at "
                 f"{c['rate_hz']:g} Hz: predicted {c['predicted_deg_h']:.4g} deg/h "
                 f"(bound {bound:.3g}), simulated {sim:.4g} +- {c['stderr_deg_h']:.2g} "
                 f"({rel}; {verdict})")
    meta = {"command": "advise", "environment": str(environment) if environment else None,
            "record": str(record) if record else None}
    with atomic_set(force):                       # every file asked for, or none
        if output:
            extra = {"verify": checks} if checks else {}
            if ests is not None:
                extra["record_estimates"] = [e.as_dict() for e in ests]
            write_yaml_artefact(output, "advise", body(adv, env, cost, extra), force=force,
                                meta=meta)
        if table:
            write_parquet(table, adv, meta, force=force)
        if figure:
            from sinscli.advise.report import figure as draw

            draw(figure, adv, f"budget {env.budget_deg_h:.3g} deg/h")
    if not quiet:                      # -q: nothing printed, the files hold it all
        for line in said:
            say(line)
    written = [str(p) for p in (output, table, figure) if p]
    if written:
        summary(quiet, "wrote " + ", ".join(written), err=True)
