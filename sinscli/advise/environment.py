"""An environment to advise on: coning components, a drift budget, candidate gyro rates.

YAML keys (SI, or with the unit suffixes of :mod:`sinscli.config`)::

    components:                      # one or more; θ_m, φ_m about x and y, ε pitch ahead
      - {theta_deg: 1.0, phi_deg: 1.0, frequency_hz: 20, epsilon_deg: 90}
    budget_deg_h: 1.0e-3             # |drift| allowed (or budget: rad/s)
    rates_hz: [100, 200, 400, 1000]  # candidate gyro sample rates
    costs: costs.yaml                # optional, relative to this file
    methods: [all]                   # optional: method names or 'all'
    law_tolerance: 0.05              # optional: relative accuracy assumed of the laws

Drift of a component (from :mod:`sinscli.drift.measure`, thesis eq. (12)): the yaw-error
slope is D = δ θ_m φ_m ω rad/s with μ = ω h, so with f in Hz

    D [°/h] = δ(μ = 2π f h, ε, θ_m, φ_m) · θ_m φ_m · 2π f · (180/π) · 3600
            = 1.296·10⁶ · δ · θ_m φ_m · f

(the sweep's ``drift_deg_h`` is ``degrees(drift) · 3600`` of the same ``drift``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from sinscli.config import build, spec
from sinscli.errors import ConfigError

#: the largest μ = ω h at which an option is considered (the laws are checked up to it);
#: a rate giving more for some component is left out
MAX_MU = 1.0
#: °/h of drift per (rad/s)
DEG_H_PER_RAD_S = 180.0 / math.pi * 3600.0


@dataclass(frozen=True)
class Component:
    """One coning component: θ = θ_m sin(ωt + ε) about x, γ = φ_m sin ωt about y."""

    theta: float = spec(unit="rad", gt=0.0, le=math.pi / 4, doc="pitch amplitude θ_m (rad)")
    phi: float = spec(unit="rad", gt=0.0, le=math.pi / 4, doc="roll amplitude φ_m (rad)")
    frequency: float = spec(unit="rad/s", cyclic=True, gt=0.0, doc="ω (rad/s)")
    epsilon: float = spec(math.pi / 2, unit="rad", ge=-2 * math.pi, le=2 * math.pi,
                          doc="phase shift ε of pitch ahead of roll (rad)")

    @property
    def frequency_hz(self) -> float:
        return self.frequency / (2 * math.pi)


@dataclass(frozen=True)
class Environment:
    components: tuple[Component, ...] = spec()
    budget: float = spec(unit="rad/s", gt=0.0, doc="drift budget |D| (rad/s)")
    rates_hz: tuple[float, ...] = spec(gt=0.0, doc="candidate gyro sample rates (Hz)")
    costs: str | None = spec(None, doc="cost table YAML (relative to the environment file)")
    methods: tuple[str, ...] = spec(("all",), doc="method names, or 'all'")
    law_tolerance: float = spec(0.05, ge=0.0, lt=1.0,
                                doc="relative accuracy assumed of the drift laws")

    def __post_init__(self):
        if not self.components:
            raise ConfigError("key 'components' is empty")
        if not self.rates_hz:
            raise ConfigError("key 'rates_hz' is empty")

    @property
    def budget_deg_h(self) -> float:
        return self.budget * DEG_H_PER_RAD_S


def environment_from_dict(raw: dict, where: str = "environment", base: Path | None = None):
    """:class:`Environment` from a mapping; ``costs`` resolved against ``base``."""
    env = build(Environment, raw, where)
    if env.costs is not None and base is not None and not Path(env.costs).is_absolute():
        from dataclasses import replace

        env = replace(env, costs=str(base / env.costs))
    top = max(c.frequency for c in env.components)
    if all(top / r > MAX_MU for r in env.rates_hz):
        raise ConfigError(f"{where}: key 'rates_hz': every rate gives μ = ω h > {MAX_MU:g} rad "
                          f"for the fastest component ({top / (2 * math.pi):g} Hz); the laws "
                          f"are checked up to {MAX_MU:g} rad: offer at least "
                          f"{top / MAX_MU:.4g} Hz")
    return env


def load_environment(path) -> Environment:
    """Read and validate an environment YAML; ConfigError naming the file and key."""
    from sinscli.io.yaml_io import read_yaml

    path = Path(path)
    return environment_from_dict(read_yaml(path), str(path), path.parent)
