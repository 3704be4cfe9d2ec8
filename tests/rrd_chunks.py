"""Reading Rerun recordings (``.rrd``) back in tests, with the SDK's reader.

Also a straightforward reference of the series envelope, for comparing the bridge with.
"""

from __future__ import annotations

import math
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


def read_blueprint(path: Path) -> dict[str, dict[str, Any]]:
    """Entity path → {component column → its last value} of the recording's last blueprint."""
    reader = RrdReader(path)
    found: dict[str, dict[str, Any]] = {}
    for chunk in reader.stream(store=reader.blueprints()[-1]):
        batch = chunk.to_record_batch()
        fields = found.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if ":" in name and batch.num_rows:
                fields[name] = batch.column(name).to_pylist()[-1]
    return found


def views(blueprint: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    """The blueprint's views: class, name, origin, contents, y range, eye and overrides."""
    found = []
    for path, fields in blueprint.items():
        if "ViewBlueprint:class_identifier" not in fields:
            continue

        def part(name: str, field: str, root: str = path) -> Any:
            value = blueprint.get(f"{root}/{name}", {}).get(field)
            return value[0] if isinstance(value, list) and len(value) == 1 else value

        overrides: dict[str, dict[str, Any]] = {}
        prefix = f"{path}/ViewContents/overrides"
        for key, values in blueprint.items():
            if key.startswith(prefix) and "/visualizers/" in key:
                entity = key[len(prefix) : key.index("/visualizers/")]
                overrides.setdefault(entity, {}).update(
                    {name: value for name, value in values.items() if "Visualizer" not in name}
                )
        found.append(
            {
                "class": fields["ViewBlueprint:class_identifier"][0],
                "name": (fields.get("ViewBlueprint:display_name") or [None])[0],
                "origin": fields["ViewBlueprint:space_origin"][0],
                "contents": blueprint.get(f"{path}/ViewContents", {}).get("ViewContents:query"),
                "range": part("ScalarAxis", "ScalarAxis:range"),
                "legend": _corner(part("PlotLegend", "PlotLegend:corner")),
                "eye": {
                    name.partition(":")[2]: value
                    for name, value in blueprint.get(f"{path}/EyeControls3D", {}).items()
                },
                "overrides": overrides,
            }
        )
    return found


def _corner(value: Any) -> str | None:
    """A legend corner's name from its stored number."""
    from rerun.blueprint.components import Corner2D

    return None if value is None else Corner2D(value).name


def reference_envelope(values: np.ndarray, max_rows: int | None) -> np.ndarray:
    """The series envelope's indices, computed the straightforward way (whole padded table).

    Buckets of ``ceil(N / (max_rows // 2))`` consecutive samples keep the samples of their
    first finite minimum and maximum (NaN and infinities left out; the first sample when
    the bucket has no finite value); at most ``max_rows`` samples keep all.
    """
    series = np.asarray(values, dtype=np.float64)
    count = len(series)
    if max_rows is None or count <= max_rows:
        return np.arange(count)
    bucket = math.ceil(count / (max_rows // 2))
    buckets = math.ceil(count / bucket)
    padded = np.full(buckets * bucket, series[-1])  # the last value moves no extreme
    padded[:count] = series
    table = padded.reshape(buckets, bucket)
    finite = np.isfinite(table)
    lowest = np.where(finite, table, np.inf).argmin(axis=1)
    highest = np.where(finite, table, -np.inf).argmax(axis=1)
    starts = np.arange(buckets) * bucket
    keep = np.zeros(buckets * bucket, dtype=bool)
    keep[np.minimum(starts + lowest, count - 1)] = True
    keep[np.minimum(starts + highest, count - 1)] = True
    return np.flatnonzero(keep[:count])
