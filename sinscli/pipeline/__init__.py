"""The attitude pipeline on a recording (thesis chapter 5): one loop, two drivers.

Calibration applied, gyro bias removed, rates turned into increments, the initial attitude
from an alignment, the truth, a reference or given values, integration relative to inertial
space or the geographic frame, a mounting rotation given or estimated, coning drift
compensated, and errors against truth or reference — every stage streamed batch by batch.

    from sinscli.pipeline import PipelineSpec, run_pipeline
    df, units, meta, lines = run_pipeline(table, PipelineSpec(method="SAKS3h4",
                                          alignment="a.yaml", earth_rate=True))

The modules: :mod:`~sinscli.pipeline.spec` (what to do, every rule between options),
:mod:`~sinscli.pipeline.run` (the drivers and the order of the steps),
:mod:`~sinscli.pipeline.passes` (the batch loop every pass runs),
:mod:`~sinscli.pipeline.history` (the whole-history stages as passes of their own),
:mod:`~sinscli.pipeline.output` (the columns written), :mod:`~sinscli.pipeline.rows`
(spans and windows found without loading the record), :mod:`~sinscli.pipeline.steps`,
:mod:`~sinscli.pipeline.calibration`, :mod:`~sinscli.pipeline.bias`,
:mod:`~sinscli.pipeline.conversion`, :mod:`~sinscli.pipeline.timebase`,
:mod:`~sinscli.pipeline.initial`, :mod:`~sinscli.pipeline.mounting`,
:mod:`~sinscli.pipeline.reference`.
"""

from sinscli.pipeline.run import PipelineSpec, integrate_file, run_pipeline

__all__ = ["PipelineSpec", "integrate_file", "run_pipeline"]
