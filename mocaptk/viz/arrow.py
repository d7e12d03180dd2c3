"""Rerun's data as Arrow record batches: one batch holds every entity of a stage, one
chunk per entity, the same chunks ``send_columns`` makes at a fraction of its per-call
cost. Only this module and :mod:`.rerun_log` know Rerun's column layout."""

from __future__ import annotations

import numpy as np


def vectors(v: np.ndarray):
    """(n, k) floats as Rerun's Arrow layout of k-vectors (fixed-size lists of float32)."""
    import pyarrow as pa

    return pa.FixedSizeListArray.from_arrays(
        pa.array(np.ascontiguousarray(v, dtype=np.float32).ravel()),
        type=pa.list_(pa.field("item", pa.float32(), nullable=False), v.shape[1]))


def index_columns(idx) -> tuple[list, list]:
    """Arrow fields and arrays of Rerun time columns, marked as indexes."""
    import pyarrow as pa

    fields, arrays = [], []
    for col in idx:
        arr = col.as_arrow_array()
        name = col.timeline_name()
        fields.append(pa.field(name, arr.type, nullable=False,
                               metadata={"rerun:kind": "index", "rerun:index_name": name}))
        arrays.append(arr)
    return fields, arrays


def data_field(entity: str, descr, arrow_type):
    """An Arrow field holding component ``descr`` of ``entity``."""
    import pyarrow as pa

    return pa.field(f"{entity}:{descr.component}", arrow_type, metadata={
        "rerun:kind": "data", "rerun:entity_path": entity, "rerun:archetype": descr.archetype,
        "rerun:component": descr.component, "rerun:component_type": descr.component_type})


def scalar_columns(rr, idx, ents: list[str], values: np.ndarray) -> tuple[list, list]:
    """``values[:, j]`` (one scalar per row, or a row of several series) as the
    ``Scalars`` of ``ents[j]``, with the time columns ``idx``: (fields, arrays)."""
    import pyarrow as pa

    descr = rr.Scalars(np.zeros(1)).as_component_batches()[0].component_descriptor()
    fields, arrays = index_columns(idx)
    for j, ent in enumerate(ents):
        v = np.ascontiguousarray(values[:, j], dtype=np.float64)
        if v.ndim == 2:  # several series per row
            v = pa.ListArray.from_arrays(np.arange(0, v.size + 1, v.shape[1], dtype=np.int32),
                                         v.ravel())
        else:
            v = pa.array(v)
        fields.append(data_field(ent, descr, v.type))
        arrays.append(v)
    return fields, arrays


def static_columns(items: dict) -> tuple[list, list]:
    """Static archetypes, ``{entity: [archetype, ...]}``, as one row each: (fields,
    arrays)."""
    import pyarrow as pa

    fields, arrays = [], []
    for ent, archetypes in items.items():
        for archetype in archetypes:
            for batch in archetype.as_component_batches():
                values = batch.as_arrow_array()
                one_row = pa.ListArray.from_arrays(pa.array([0, len(values)], pa.int32()),
                                                   values)
                fields.append(data_field(ent, batch.component_descriptor(), one_row.type))
                arrays.append(one_row)
    return fields, arrays


def transform_columns(rr, idx, poses: dict) -> tuple[list, list]:
    """Per entity, rows of (translation (n, 3), quaternion xyzw (n, 4)[, scale (n, 3)])
    as ``Transform3D`` columns with the time columns ``idx``: (fields, arrays)."""
    descr = {b.component_descriptor().component: b.component_descriptor()
             for b in rr.Transform3D(translation=[0, 0, 0], quaternion=rr.Quaternion(
                 xyzw=[0, 0, 0, 1]), scale=[1, 1, 1]).as_component_batches()}
    fields, arrays = index_columns(idx)
    for ent, pose in poses.items():
        names = ("Transform3D:translation", "Transform3D:quaternion", "Transform3D:scale")
        for name, v in zip(names, pose):
            values = vectors(v)
            fields.append(data_field(ent, descr[name], values.type))
            arrays.append(values)
    return fields, arrays


def frame_transform_columns(rr, idx, transforms: dict) -> tuple[list, list]:
    """Per entity, rows of (translation (n, 3), quaternion xyzw (n, 4), parent frame,
    child frame): ``Transform3D`` columns between two named frames, with the time
    columns ``idx``: (fields, arrays)."""
    import pyarrow as pa

    descr = {b.component_descriptor().component: b.component_descriptor()
             for b in rr.Transform3D(translation=[0, 0, 0], quaternion=rr.Quaternion(
                 xyzw=[0, 0, 0, 1]), parent_frame="a", child_frame="b").as_component_batches()}
    fields, arrays = index_columns(idx)
    for ent, (t, q, parent, child) in transforms.items():
        n = len(t)
        for name, values in (("translation", vectors(t)), ("quaternion", vectors(q)),
                             ("parent_frame", pa.array([parent] * n, pa.utf8())),
                             ("child_frame", pa.array([child] * n, pa.utf8()))):
            d = descr[f"Transform3D:{name}"]
            fields.append(data_field(ent, d, values.type))
            arrays.append(values)
    return fields, arrays


def point_columns(rr, idx, points: dict) -> tuple[list, list]:
    """Points3D rows, one per frame, of several entities: (fields, arrays). Per
    entity: ``pos`` (T, M, 3), ``keep`` (T, M) the samples to show (their marker index
    is the keypoint id), optional ``colors`` (T, M) packed RGBA, ``radii``, ``class_ids``."""
    import pyarrow as pa

    descr = {b.component_descriptor().component.split(":")[1]: b.component_descriptor()
             for b in rr.Points3D(np.zeros((1, 3)), colors=[0], radii=[0], class_ids=[0],
                                  keypoint_ids=[0]).as_component_batches()}
    fields, arrays = index_columns(idx)
    done = {}  # identical positions and masks are sent once, shared between entities
    for ent, p in points.items():
        pos, keep = p["pos"], p["keep"]
        key = (id(pos), id(keep))
        if key not in done:
            if keep.all():
                flat = pos.reshape(-1, 3)
                ids = np.tile(np.arange(pos.shape[1], dtype=np.uint16), pos.shape[0])
            else:
                flat, ids = pos[keep], np.nonzero(keep)[1].astype(np.uint16)
            offsets = np.zeros(len(keep) + 1, dtype=np.int32)
            np.cumsum(keep.sum(axis=1), out=offsets[1:])
            offsets = pa.array(offsets)
            done[key] = offsets, {"positions": vectors(flat), "keypoint_ids": pa.array(ids)}
        offsets, cols = done[key]
        cols = dict(cols)
        n = len(cols["keypoint_ids"])
        if "colors" in p:
            cols["colors"] = pa.array(p["colors"][keep])
        if "radii" in p:
            cols["radii"] = pa.array(np.full(n, p["radii"], dtype=np.float32))
        if p.get("class_ids"):
            cols["class_ids"] = pa.array(np.zeros(n, dtype=np.uint16))
        for name, values in cols.items():
            column = pa.ListArray.from_arrays(offsets, values)
            fields.append(data_field(ent, descr[name], column.type))
            arrays.append(column)
    return fields, arrays


def send(rec, fields: list, arrays: list, *, static: bool = False) -> None:
    """One Arrow batch of columns to the recording ``rec``: Rerun makes a chunk per
    entity; ``static`` for a batch without index columns."""
    import pyarrow as pa

    batch = pa.RecordBatch.from_arrays(arrays, schema=pa.schema(fields))
    if static:
        rec.send_record_batch(batch, index=None)
    else:
        rec.send_record_batch(batch)
