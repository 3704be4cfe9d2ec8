"""Reading Rerun recordings (``.rrd``) back in tests, with the SDK's reader."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from rerun.chunk import RrdReader


def read_chunks(path: Path) -> dict[str, list[pa.RecordBatch]]:
    """Entity path → record batches of its temporal chunks (static ones under 'static:')."""
    chunks: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(path).stream():
        key = ("static:" if chunk.is_static else "") + chunk.entity_path
        chunks.setdefault(key, []).append(chunk.to_record_batch())
    return chunks


def column(batches: list[pa.RecordBatch], name: str) -> list[Any]:
    values: list[Any] = []
    for batch in batches:
        values += batch.column(name).to_pylist()
    return values


def rows(batches: list[pa.RecordBatch]) -> int:
    return sum(batch.num_rows for batch in batches)


def scalars(batches: list[pa.RecordBatch]) -> np.ndarray:
    return np.array([np.nan if v is None else v[0] for v in column(batches, "Scalars:scalars")])
