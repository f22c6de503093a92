"""A task's result <-> a pyarrow Table: the one form results are kept in (in memory and
in the partial-results store), so a result read back from a part is the very same as one
computed now. Float64 values pass through Arrow and Parquet bit for bit."""

from __future__ import annotations

import json

import numpy as np

#: schema-metadata key of the trailing shapes of :class:`Arrays` columns
SHAPES_KEY = b"sinscli_shapes"


class Rows:
    """A list of flat dicts (one per table row: str, float, int values)."""

    @staticmethod
    def encode(rows):
        import pyarrow as pa

        return pa.Table.from_pylist(list(rows))

    @staticmethod
    def decode(table) -> list[dict]:
        return table.to_pylist()


class Arrays:
    """A dict of numpy arrays sharing their first (row) axis; trailing axes are kept as
    fixed-size lists, their shapes in the schema metadata. Decoded arrays are
    C-contiguous (a caller whose reductions depend on another memory layout restores it:
    numpy adds in memory order)."""

    @staticmethod
    def encode(arrays: dict):
        import pyarrow as pa

        columns, shapes = {}, {}
        for name, value in arrays.items():
            a = np.ascontiguousarray(value)
            shapes[name] = list(a.shape[1:])
            if a.ndim == 1:
                columns[name] = pa.array(a)
            else:
                width = int(np.prod(a.shape[1:]))
                columns[name] = pa.FixedSizeListArray.from_arrays(pa.array(a.reshape(-1)), width)
        return pa.table(columns, metadata={SHAPES_KEY: json.dumps(shapes).encode()})

    @staticmethod
    def decode(table) -> dict:
        shapes = json.loads(table.schema.metadata[SHAPES_KEY])
        out = {}
        for name in table.column_names:
            col = table.column(name).combine_chunks()
            shape = (len(col), *shapes[name])
            flat = (col.flatten() if len(shape) > 1 else col).to_numpy(zero_copy_only=False)
            out[name] = flat.reshape(shape).copy()
        return out
