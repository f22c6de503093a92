"""Cost of a method per gyro sample, from a table that ``make bench`` measures
(``benchmarks/bench_costs.py`` writes ``runs/bench/costs.yaml``); a table measured on
the development machine ships as ``configs/advise/costs.yaml``.

Kind ``advise_costs``: ``machine`` (how and where measured), ``ns_per_sample`` {method:
ns of one core per gyro sample, ``integrate()`` on a record in memory},
``compensation_ns_per_sample`` (the coning estimator over sliding windows, per sample).
"""

from __future__ import annotations

from pathlib import Path

from sinscli.errors import ArtefactError
from sinscli.io.yaml_io import YamlKind, read_yaml_artefact, register_yaml_kind

KIND = register_yaml_kind(YamlKind("advise_costs", required=(
    "machine", "ns_per_sample", "compensation_ns_per_sample")))

#: the table shipped with sinscli (measured on the development machine)
DEFAULT = Path(__file__).resolve().parents[2] / "configs" / "advise" / "costs.yaml"


class Costs:
    """ns per gyro sample of each method, and % of one core at a rate."""

    def __init__(self, ns: dict, compensation_ns: float, machine: dict, source: str):
        self.ns, self.compensation_ns, self.machine, self.source = ns, compensation_ns, \
            machine, source

    def of(self, method) -> float:
        """ns per sample of ``method`` (NaN when the table lacks it)."""
        return float(self.ns.get(method.name, float("nan")))

    @staticmethod
    def core_pct(ns: float, rate_hz) -> float:
        return ns * 1e-9 * rate_hz * 100.0


def load_costs(path=None, named_by=None) -> Costs:
    """The cost table at ``path`` (default: :data:`DEFAULT`); ``named_by``: the
    environment file whose key ``costs`` gave it (named when the table cannot be read)."""
    import math

    path = Path(path) if path is not None else DEFAULT
    if named_by is not None and not path.is_file():
        raise ArtefactError(f"{named_by}: key 'costs': {path}: no such file")
    doc = read_yaml_artefact(path, "advise_costs")
    ns = doc["ns_per_sample"]
    if not isinstance(ns, dict) or not ns:
        raise ArtefactError(f"{path}: key 'ns_per_sample' must be a non-empty mapping")
    for name, v in ns.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v < math.inf:
            raise ArtefactError(f"{path}: key 'ns_per_sample.{name}' must be a positive, "
                                f"finite number (got {v!r})")
    comp = doc["compensation_ns_per_sample"]
    if isinstance(comp, bool) or not isinstance(comp, (int, float)) or not 0 <= comp < math.inf:
        raise ArtefactError(f"{path}: key 'compensation_ns_per_sample' must be a "
                            f"non-negative, finite number (got {comp!r})")
    return Costs({str(k): float(v) for k, v in ns.items()}, float(comp), doc["machine"],
                 str(path))
