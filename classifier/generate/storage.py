"""On-disk layout of a dataset run: chunked part files while it runs, one Parquet file at the end.

While ``clamp generate --out FILE`` runs, finished chunks go to ``FILE.parts/part-<i0>-<i1>.parquet``
(samples i0..i1-1), each written to a temporary name and renamed atomically, so every file there is
complete and readable at any moment; ``FILE.parts/manifest.json`` records what the run is (spec hash,
seed, FMU, chunk size, start time) so ``--resume`` continues the same run and nothing else. When all
chunks are there they are streamed, in sample order, into ``FILE`` (again via a temporary name), and the
parts folder is removed.

File-level metadata of ``FILE`` (keys ``clamp.*``; values UTF-8 text): spec (the spec file's text),
spec_sha256, spec_path, seed, samples, package_version, fmu_guid, fmi_version, fmu_sha256,
created_utc (ISO 8601, the run's start), frequency_grid_hz (JSON list), curve_keys (JSON list),
features (``classifier.features`` or ``unavailable``), status_counts (JSON). Columns carry a ``unit``.

Example
-------
>>> import pyarrow.parquet as pq
>>> meta = read_metadata("out/train.parquet")                          # doctest: +SKIP
>>> meta["seed"], meta["fmi_version"]                                  # doctest: +SKIP
('20210101', '2.0')
"""
from __future__ import annotations

import json
import os
import re
import shutil
from collections import Counter
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from ..features import FEATURE_NAMES
from .pairs import pair_schema
from .spec import Spec

PART = re.compile(r"^part-(\d{8})-(\d{8})\.parquet$")
MANIFEST = "manifest.json"

UNITS = {"sample": "-", "status": "-", "message": "-", "torque": "N m", "severity": "-", "severity_rank": "-",
         "clearance": "m", "nut_factor": "-", "preload": "N", "unseated": "-", "m": "kg", "k": "N/m",
         "c": "N s/m", "b": "N/m^3", "F_c": "N", "v_eps": "m/s"}
INTS = ("sample", "severity_rank")
STRINGS = ("status", "message", "severity")


def schema_for(spec: Spec) -> pa.Schema:
    """The columns of a dataset made from ``spec`` (fixed before any sample runs); a paired spec
    (``[pairs]``) has the columns of :func:`classifier.generate.pairs.pair_schema`."""
    if spec.pairs is not None:
        return pair_schema(spec)
    fields = []
    for name, unit in UNITS.items():
        kind = pa.int64() if name in INTS else pa.string() if name in STRINGS else pa.float64()
        fields.append(pa.field(name, kind, metadata={"unit": unit}))
    for key in spec.curve_keys():
        fields += [pa.field(f"T_{key}", pa.list_(pa.float64()),
                            metadata={"unit": "-", "grid": "clamp.frequency_grid_hz"}),
                   pa.field(f"f_res_{key}", pa.float64(), metadata={"unit": "Hz"}),
                   pa.field(f"T_peak_{key}", pa.float64(), metadata={"unit": "-"}),
                   pa.field(f"status_{key}", pa.string(), metadata={"unit": "-"})]
    for name in FEATURE_NAMES:
        fields.append(pa.field(f"feat_{name}", pa.float64(), metadata={"unit": "see classifier.features"}))
    for name in FEATURE_NAMES:
        fields.append(pa.field(f"clean_feat_{name}", pa.float64(),
                               metadata={"unit": "see classifier.features", "noise": "none (ceiling only)"}))
    return pa.schema(fields)


def rows_to_table(rows: list[dict], schema: pa.Schema) -> pa.Table:
    """Rows (dicts) as a table of exactly ``schema``'s columns; missing values become nulls."""
    cols = {f.name: [r.get(f.name) for r in rows] for f in schema}
    return pa.table({name: pa.array(values, type=schema.field(name).type) for name, values in cols.items()},
                    schema=schema)


def parts_dir(out: Path) -> Path:
    return out.with_name(out.name + ".parts")


def _atomic_write_table(table: pa.Table, path: Path):
    tmp = path.with_name(path.name + ".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def write_part(folder: Path, i0: int, i1: int, rows: list[dict], schema: pa.Schema) -> Path:
    """Write samples i0..i1-1 (sorted by sample) as one part file, atomically."""
    rows = sorted(rows, key=lambda r: r["sample"])
    if [r["sample"] for r in rows] != list(range(i0, i1)):
        raise RuntimeError(f"chunk {i0}-{i1} came back with samples {[r['sample'] for r in rows]}")
    path = folder / f"part-{i0:08d}-{i1:08d}.parquet"
    _atomic_write_table(rows_to_table(rows, schema), path)
    return path


def done_chunks(folder: Path) -> set[tuple[int, int]]:
    """(i0, i1) of every complete part file in ``folder`` (temporary files are not parts)."""
    if not folder.is_dir():
        return set()
    return {(int(m.group(1)), int(m.group(2))) for p in folder.iterdir() if (m := PART.match(p.name))}


def write_manifest(folder: Path, manifest: dict):
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=1, sort_keys=True))
    os.replace(tmp, folder / MANIFEST)


def read_manifest(folder: Path) -> dict | None:
    p = folder / MANIFEST
    return json.loads(p.read_text()) if p.is_file() else None


def file_metadata(spec: Spec, manifest: dict, status_counts: dict) -> dict[str, str]:
    """The ``clamp.*`` file-level metadata (all values text)."""
    meta = {
        "spec": spec.text, "spec_sha256": spec.sha256, "spec_path": spec.path, "seed": str(spec.seed),
        "samples": str(spec.samples), "package_version": manifest["package_version"],
        "fmu_guid": manifest["fmu_guid"], "fmi_version": manifest["fmi_version"],
        "fmu_sha256": manifest["fmu_sha256"], "created_utc": manifest["created_utc"],
        "frequency_grid_hz": json.dumps([float(f) for f in spec.grid]),
        "curve_keys": json.dumps(spec.curve_keys()),
        "features": "classifier.features",
        "status_counts": json.dumps(status_counts, sort_keys=True),
    }
    return {f"clamp.{k}": v for k, v in meta.items()}


def merge(folder: Path, out: Path, spec: Spec, manifest: dict) -> dict:
    """Stream all parts, in sample order, into ``out`` (atomic); remove ``folder``. Returns status counts.

    Memory: one part at a time.
    """
    chunks = sorted(done_chunks(folder))
    expected, covered = 0, []
    for i0, i1 in chunks:
        if i0 != expected:
            raise RuntimeError(f"{folder}: samples {expected}..{i0 - 1} are missing")
        expected = i1
        covered.append(folder / f"part-{i0:08d}-{i1:08d}.parquet")
    if expected != spec.samples:
        raise RuntimeError(f"{folder}: samples {expected}..{spec.samples - 1} are missing")
    counts: Counter = Counter()
    for p in covered:
        counts.update(pq.read_table(p, columns=["status"]).column("status").to_pylist())
    schema = pq.read_schema(covered[0]).remove_metadata()
    schema = schema.with_metadata(file_metadata(spec, manifest, dict(counts)))
    tmp = out.with_name(out.name + ".tmp")
    with pq.ParquetWriter(tmp, schema) as writer:
        for p in covered:
            writer.write_table(pq.read_table(p).replace_schema_metadata(schema.metadata))
    os.replace(tmp, out)
    shutil.rmtree(folder)
    return dict(counts)


def read_metadata(path: str | os.PathLike) -> dict[str, str]:
    """The ``clamp.*`` metadata of a dataset file, without the prefix."""
    meta = pq.read_schema(path).metadata or {}
    return {k.decode()[6:]: v.decode() for k, v in meta.items() if k.startswith(b"clamp.")}
