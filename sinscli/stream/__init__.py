"""A record integrated in batches, memory bounded by the batch.

- :mod:`~sinscli.stream.source`: a sinscli Parquet table read in batches, checked as the
  whole-table reader checks it (and a table in memory read the same way);
- :mod:`~sinscli.stream.prepare`: the per-sample steps compiled (gyro samples with a bias
  removed, finiteness and time-base figures in one pass);
- :mod:`~sinscli.stream.engine`: :class:`~sinscli.stream.engine.AttitudeStream`, the
  integration carried across batches, bit for bit one pass;
- :mod:`~sinscli.stream.fused`: the attitude table's columns from the raw DCMs in one
  compiled pass;
- :mod:`~sinscli.stream.sink`: the table written batch by batch in a background thread
  (or gathered in memory);
- :mod:`~sinscli.stream.threads`: the reading and writing stages beside the computation.

The pipeline that strings them together is :mod:`sinscli.pipeline` (its batch loop:
:mod:`sinscli.pipeline.passes`).
"""
