"""What an environment must be before any law is evaluated: methods that take gyro data,
frequencies not commensurate (imported by the environment's loader and by the advice)."""

from __future__ import annotations


def method_list(names, where: str = "key 'methods'"):
    """The registered methods ``names`` (or every one taking gyro data for ``all``);
    ConfigError naming ``where`` for an unknown or analytic-rate one, or none."""
    from sinscli.errors import ConfigError
    from sinscli.integrators import REGISTRY, get_method

    if tuple(names) == ("all",):
        # an analytic-rate method needs the rate at arbitrary nodes: no gyro gives it
        return [m for m in REGISTRY.values() if m.input != "analytic"]
    if not names:
        raise ConfigError(f"{where}: no method given (a list of names, or [all])")
    out = []
    for n in names:
        try:
            m = get_method(n)
        except Exception:
            from sinscli.integrators.registry import did_you_mean

            raise ConfigError(f"{where}: unknown method {n!r}{did_you_mean(n)} (`sinscli "
                              "methods` lists them)") from None
        if m.input == "analytic":
            raise ConfigError(f"{where}: {n!r} needs the analytic rate, not a gyro")
        out.append(m)
    return out


def check_commensurate(components, where: str = "environment"):
    """ConfigError when the components' frequencies are commensurate to fourth order."""
    from sinscli.drift.laws_multi import commensurate
    from sinscli.errors import ConfigError

    if len(components) < 2:
        return
    n = commensurate([c.frequency for c in components])
    if n is not None:
        terms = " + ".join(f"{k}·f{i + 1}" for i, k in enumerate(n) if k)
        freqs = ", ".join(f"f{i + 1} = {c.frequency_hz:g} Hz" for i, c in enumerate(components))
        raise ConfigError(f"{where}: key 'components': commensurate frequencies ({terms} = 0; "
                          f"{freqs}): the motion is periodic, its drift depends on the "
                          "initial phases; no phase-averaged law")
