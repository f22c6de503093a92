import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli


@pytest.fixture
def run():
    """Invoke the CLI; returns the click Result (stderr kept separate)."""
    runner = CliRunner()

    def _run(*args):
        return runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
    return _run


def write_raw_parquet(path, df, meta=None):
    """A Parquet file with arbitrary (possibly wrong) sinscli metadata."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    if meta is not None:
        table = table.replace_schema_metadata({b"sinscli": json.dumps(meta).encode()})
    pq.write_table(table, path)


def imu_frame(n=50, h=0.01):
    t = h * np.arange(1, n + 1)
    df = pd.DataFrame({"t": t, "gyro_x": np.full(n, 1e-4), "gyro_y": np.zeros(n),
                       "gyro_z": np.zeros(n)})
    units = {"t": "s", "gyro_x": "rad", "gyro_y": "rad", "gyro_z": "rad"}
    meta = {"schema": "imu", "schema_version": 1, "units": units, "gyro_kind": "increment",
            "accel_kind": "specific_force", "sample_interval_s": h, "frame": "enu-rfu"}
    return df, units, meta


def command_tree():
    """Every (command path, click command) of `sinscli`, groups and their leaves, walked from
    the command table (so a new command is covered without listing it)."""
    from click import Context, Group

    out = [([], cli)]

    def walk(group, path):
        ctx = Context(group)
        for name in group.list_commands(ctx):
            cmd = group.get_command(ctx, name)
            out.append((path + [name], cmd))
            if isinstance(cmd, Group):
                walk(cmd, path + [name])
    walk(cli, [])
    return out
