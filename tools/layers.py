"""The layers of the sinscli package, lowest first: every top-level package and module of
``sinscli/`` is placed in exactly one, and an import (at module level or inside a
function) may only go to the same layer or a lower one. ``tests/test_repo_imports.py``
checks it on the import graph of :mod:`import_graph`, at package level; a package or
module missing from :data:`LAYERS` fails that test, so a new one must be placed here.

Why each package sits where it does (what it imports decides, not its name):

- ``base``: no sinscli imports beyond this layer. ``statics`` (the static detector) needs
  only numpy, and every domain package and the pipeline use it. ``units`` holds standard gravity and the
  recording unit tables, which both the importer and the calibration read.
- ``io``: tables (Parquet, schemas), YAML, atomic writes; ``distributed`` runs a study's
  tasks and keeps their results in Parquet parts: it knows nothing of the domain, and the
  domain's studies (``calibration.study``, ``drift.sweep``) hand it their tasks.
- ``domain``: the models and algorithms. ``stream`` is the integrators' batched engine
  (it imports only integrators, attitude and io; ``drift.measure`` integrates long
  records with it), so it sits here, beside the integrators; no package cycle here.
- ``recordings``: real recordings -> IMU tables; it needs the domain's checks and models
  but gets the calibration schedule reader passed in by its caller.
- ``pipelines``: the attitude pipeline on a recording.
- ``api``: the public Python API (``sinscli.api``, the simulations in ``api_simulate``) and
  its typed artefacts (``artefacts``: a calibration applies through the pipeline's
  calibration step); ``sinscli`` itself names the API's module only by string, loaded on
  first use (a declared registry below).
- ``report``: the report, its items and the analysis behind them (``report.chapter5``,
  ``report.attitude_figures``); ``plot``, the figure of one artefact.
- ``cli``: the command line (``__main__`` runs it).
"""

from __future__ import annotations

#: layer name -> the top-level packages and modules in it (``sinscli`` is the __init__)
LAYERS: dict[str, tuple[str, ...]] = {
    "base": ("sinscli", "sinscli.errors", "sinscli.units", "sinscli.memory",
             "sinscli.numba_cache", "sinscli.compiled", "sinscli.statics",
             "sinscli.static_intervals"),
    "io": ("sinscli.io", "sinscli.distributed"),
    "domain": ("sinscli.attitude", "sinscli.earth", "sinscli.config", "sinscli.sensors",
               "sinscli.motion", "sinscli.integrators", "sinscli.stream", "sinscli.drift",
               "sinscli.alignment", "sinscli.calibration", "sinscli.noise",
               "sinscli.plausibility", "sinscli.advise"),
    "recordings": ("sinscli.recordings",),
    "pipelines": ("sinscli.pipeline",),
    "api": ("sinscli.artefacts", "sinscli.api", "sinscli.api_simulate"),
    "report": ("sinscli.report", "sinscli.plot"),
    "cli": ("sinscli.cli", "sinscli.__main__"),
}

#: modules holding a registry that names modules of higher layers by string, loaded with
#: importlib when asked (dependency inversion by design): module -> what the registry is.
#: A string reference to a higher layer from any other module is an upward edge.
REGISTRIES: dict[str, str] = {
    "sinscli.compiled.build": "the modules whose kernels it compiles ahead of time "
                              "(KERNEL_MODULES)",
    "sinscli": "the public API's names, loaded from API_MODULE on first use (so that "
               "`import sinscli` stays cheap)",
    "sinscli.io.schemas": "the table schemas registered by the modules that write them "
                          "(SCHEMA_MODULES) and the frame names of the attitude conventions "
                          "(FRAMES_MODULE)",
}


def layer_of() -> dict[str, int]:
    """Top-level package or module -> its layer's rank (0 = lowest)."""
    out: dict[str, int] = {}
    for rank, names in enumerate(LAYERS.values()):
        for name in names:
            if name in out:
                raise ValueError(f"{name} is placed in two layers")
            out[name] = rank
    return out


def layer_name(rank: int) -> str:
    return list(LAYERS)[rank]
