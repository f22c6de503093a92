"""`sinscli methods`: the registry, one line per method."""

from __future__ import annotations

import click


class _RegistryEquations(click.Choice):
    """The kinematic equations of the registered methods, read when first needed (so
    ``sinscli --help`` does not import the registry)."""

    def __init__(self):
        super().__init__([])

    @property
    def choices(self):
        from sinscli.integrators import equations

        return tuple(equations())

    @choices.setter
    def choices(self, value):
        pass


@click.command(name="methods")
@click.option("--equation", type=_RegistryEquations(),
              help="Only methods for this kinematic equation (those of the registry).")
@click.option("--json", "as_json", is_flag=True,
              help="One JSON object per method, one per line (for scripts).")
def methods(equation, as_json):
    """List integration methods: name, equation, gyro samples per update, order, input.

    \b
    The 'order' column counts a different thing per kind of method; the column
    'order counts' says which:
      approximations  Picard methods: successive approximations n kept
      rule order      Runge–Kutta, trapezoids, Heun, rectangles: order of the rule
      coning order    rotation-vector coning algorithms: power of μ in their coning
                      drift under classical coning
    'samples' is the number of gyro samples an update advances (update interval
    T = samples · h).

    \b
    Example:
      sinscli methods --equation poisson
      sinscli methods --json
    """
    from sinscli.cli.main import json_report

    report = json_report()
    if report is not None:               # sinscli --json: the data as JSON, nothing else
        as_json, report["done"] = True, True
    from sinscli.integrators import REGISTRY

    if as_json:
        import json

        for m in REGISTRY.values():
            if not equation or m.equation == equation:
                click.echo(json.dumps({"name": m.name, "equation": m.equation,
                                       "samples": m.span, "order": m.order,
                                       "input": m.input, "order_counts": m.order_means,
                                       "output": m.output, "aliases": list(m.aliases),
                                       "family": m.family, "description": m.description}))
        return
    click.echo(f"{'name':<26} {'equation':<10} {'samples':>7} {'order':>5}  {'input':<9} "
               f"{'order counts':<15} description")
    for m in REGISTRY.values():
        if equation and m.equation != equation:
            continue
        alias = f" [alias {', '.join(m.aliases)}]" if m.aliases else ""
        click.echo(f"{m.name:<26} {m.equation:<10} {m.span:>7} {m.order or '-':>5}  "
                   f"{m.input:<9} {m.order_means:<15} "
                   f"{m.description}{alias}")

