"""Result writers: NetCDF (xarray, engine h5netcdf) with NetCDF-safe attrs, and JSON summaries."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

__all__ = ["netcdf_engine", "netcdf_safe_attrs", "to_jsonable", "write_json", "write_netcdf"]


def to_jsonable(obj):
    """A copy of ``obj`` made of plain JSON types: numpy scalars and arrays become Python floats
    and lists, NaN and infinities become None (JSON null), tuples become lists."""
    import numpy as np

    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, bool | np.bool_):
        return bool(obj)
    if isinstance(obj, int | np.integer):
        return int(obj)
    if isinstance(obj, float | np.floating):
        value = float(obj)
        return value if math.isfinite(value) else None
    if obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    return str(obj)


def netcdf_safe_attrs(attrs: Mapping) -> dict:
    """Attributes NetCDF can store: numbers, strings and 1-D number lists pass; bools become 0/1;
    None becomes ""; dicts and nested lists become JSON strings."""
    import numpy as np

    out = {}
    for key, value in attrs.items():
        if isinstance(value, bool | np.bool_):
            out[key] = int(value)
        elif value is None:
            out[key] = ""
        elif isinstance(value, str | int | float | np.integer | np.floating):
            out[key] = value
        elif isinstance(value, list | tuple | np.ndarray) and all(
                isinstance(v, int | float | np.integer | np.floating)
                and not isinstance(v, bool) for v in np.ravel(np.asarray(value, dtype=object))
        ) and np.ndim(value) == 1 and len(value) > 0:
            out[key] = np.asarray(value, dtype=float)
        else:
            out[key] = json.dumps(to_jsonable(value), sort_keys=True)
    return out


def write_netcdf(ds, path) -> Path:
    """Write a Dataset to NetCDF atomically, with NetCDF-safe attrs (engine: netcdf_engine()).

    Parameters
    ----------
    ds : xarray.Dataset
        The result; its attrs and its variables' attrs are made NetCDF-safe in a copy.
    path : str or os.PathLike
        Destination file (its directory is created).

    Returns
    -------
    pathlib.Path
        The written file.
    """
    from skisim import __version__

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = ds.copy()
    out.attrs = netcdf_safe_attrs({**ds.attrs, "skisim_version": __version__})
    for name in out.variables:
        out[name].attrs = netcdf_safe_attrs(ds[name].attrs)
    tmp = path.with_name(path.name + ".tmp")
    engine = netcdf_engine()
    out.attrs["netcdf_engine"] = engine
    out.to_netcdf(tmp, engine=engine)
    os.replace(tmp, path)
    return path


def netcdf_engine() -> str:
    """"h5netcdf" (NetCDF-4) when its HDF5 backend h5py is installed, else "scipy" (NetCDF-3,
    readable by xarray all the same). h5netcdf >= 1.5 no longer pulls in h5py by itself."""
    try:
        import h5py  # noqa: F401
    except ImportError:
        return "scipy"
    return "h5netcdf"


def write_json(obj, path) -> Path:
    """Write ``obj`` as JSON (NaN -> null) to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(to_jsonable(obj), indent=2, allow_nan=False) + "\n",
                    encoding="utf-8")
    return path
