"""Deterministic `.npz` bytes: numpy's own `savez` stamps each member with the current time,
so the same arrays would hash differently on every run. Members here get a fixed timestamp and
sorted order; `numpy.load` reads the result like any npz.
"""

from __future__ import annotations

import io
import zipfile

import numpy as np

FIXED_TIME = (1980, 1, 1, 0, 0, 0)


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """Arrays -> deflated npz bytes that depend only on the arrays' names, dtypes and values."""
    sink = io.BytesIO()
    with zipfile.ZipFile(sink, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(arrays):
            member = io.BytesIO()
            np.save(member, np.ascontiguousarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=FIXED_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, member.getvalue())
    return sink.getvalue()
