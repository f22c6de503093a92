"""The attitude pipeline on a recording (thesis chapter 5): calibration applied, gyro bias
removed, rates turned into increments, the initial attitude from an alignment, the truth,
a reference or given values, integration relative to inertial space or the geographic
frame, a mounting rotation given or estimated, and errors against truth or reference.

    from sinscli.pipeline import PipelineSpec, run_pipeline
    df, units, meta, lines = run_pipeline(table, PipelineSpec(method="SAKS3h4",
                                          alignment="a.yaml", earth_rate=True))

The modules: :mod:`~sinscli.pipeline.run` (the order of the steps),
:mod:`~sinscli.pipeline.calibration`, :mod:`~sinscli.pipeline.bias`,
:mod:`~sinscli.pipeline.conversion`, :mod:`~sinscli.pipeline.timebase`,
:mod:`~sinscli.pipeline.initial`, :mod:`~sinscli.pipeline.mounting`,
:mod:`~sinscli.pipeline.reference`, :mod:`~sinscli.pipeline.analysis` (figures of an
attitude history used by the chapter-5 checks).
"""

from sinscli.pipeline.run import PipelineSpec, run_pipeline

__all__ = ["PipelineSpec", "run_pipeline"]
