"""A calibrated record: a calibration applied to an IMU Parquet, streamed batch by batch.

Every numeric column is carried over; the gyro and accelerometer columns become
``K⁻¹ (U − B)`` (less ``G f`` for a gyro g-sensitivity) per triad
(:func:`sinscli.pipeline.calibration.calibrate_outputs`), raw counts turn into rad/s and
m/s², and the metadata records the calibration (its file, the compatibility figures) and
``calibrated: true``. Text columns (section labels) are not carried: the calibrated record
is a recording, not a session. The calibration is refused, before anything is written, on a
record of other units or another sensor layout.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sinscli.errors import SinsError


def apply_to_file(calibration, record: Path | str, output: Path | str, force: bool = False,
                  batch_rows: int | None = None) -> dict:
    """Write ``record`` calibrated by ``calibration`` to ``output``.

    Parameters
    ----------
    calibration : a calibration YAML path, or its document (dict).
    record : an IMU Parquet (raw or SI outputs, rates or increments).
    output : the calibrated IMU Parquet (written atomically; refused if it exists unless
        ``force``).
    batch_rows : rows per batch [default: the stream's].

    Returns
    -------
    dict
        The ``calibration`` metadata entry of the output (compatibility figures) with the
        rows written under ``rows``.
    """
    from sinscli.io.atomic import atomic_path
    from sinscli.io.schemas import ACCEL, ACCEL_KIND_UNITS, GYRO, GYRO_KIND_UNITS, T, get_schema
    from sinscli.pipeline import calibration as cal
    from sinscli.stream.sink import TableSink
    from sinscli.stream.source import BATCH_ROWS, TableStream

    doc, name = cal.resolve_calibration(calibration)
    src = TableStream(record, "imu")
    meta = dict(src.meta)
    where = str(src.path)
    info = cal.check_compatible(doc, name, {**meta, "units": meta.get("units", {})}, where)
    units = dict(meta.get("units", {}))
    triads = [(t, cols, key, table) for t, cols, key, table in
              (("accel", ACCEL, "accel_kind", ACCEL_KIND_UNITS),
               ("gyro", GYRO, "gyro_kind", GYRO_KIND_UNITS))
              if isinstance(doc.get(t), dict) and src.has(*cols)]
    if not triads:
        raise SinsError(f"{where}: no columns of the calibration's triads "
                        f"({', '.join(t for t in ('gyro', 'accel') if t in doc)})",
                        file=str(name))
    kinds = {t: meta[key] for t, _, key, _ in triads}
    names = [c for c in src.columns if c in src.numeric]
    h = float(meta["sample_interval_s"])
    out_kinds = {}
    with atomic_path(output, force) as tmp:
        sink = None
        try:
            t_before = None
            for first, cols in src.batches(names, batch_rows=batch_rows or BATCH_ROWS):
                t = cols[T]
                prev = float(t[0]) - h if t_before is None else t_before
                step = np.diff(t, prepend=prev)
                t_before = float(t[-1])
                given = {t: (np.stack([cols[c] for c in tc], axis=1), kinds[t])
                         for t, tc, _, _ in triads}
                try:
                    done = cal.calibrate_triads(doc, given, step)
                except SinsError as exc:
                    raise exc.located(where)
                for triad, tc, key, table in triads:
                    values, out_kinds[triad] = done[triad]
                    for j, c in enumerate(tc):
                        cols[c] = values[:, j]
                if sink is None:
                    for triad, tc, key, table in triads:
                        units.update({c: table[out_kinds[triad]] for c in tc})
                    sink = TableSink(tmp, get_schema("imu"), names, units)
                sink.write(cols)
            if sink is None:
                raise SinsError(f"{where}: no rows")
            info = {**info, "rows": sink.rows}
            out_meta = {k: v for k, v in meta.items()
                        if k not in ("units", "schema", "schema_version", "package_version")}
            for triad, tc, key, table in triads:
                out_meta[key] = out_kinds[triad]
            dropped = [c for c in src.columns if c not in names]
            out_meta.update({"calibrated": True, "calibration": info, "calibrated_from": where})
            if dropped:
                out_meta["dropped_columns"] = dropped
            sink.close(out_meta)
        except BaseException:
            if sink is not None:
                sink.abandon()
            raise
    return info
