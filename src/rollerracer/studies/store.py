"""The result of a study on disk: an xarray Dataset in a Zarr store, written chunk by chunk.

Layout: one variable per quantity over the study's dims (plus ``xy`` or ``turn`` for vector
quantities), ``error`` (int8 codes, attributes ``flag_values`` and ``flag_meanings``), a
coordinate per axis (and, for a sampling design, the sampled keys along ``sample``), all with
``long_name`` and ``units``; the attributes hold the study file (``study``), its canonical
form (``study_fingerprint``) and the package version. The Zarr chunks are the study's chunks.

Commit protocol (resume after a crash or ``kill -9``): the variables of a chunk are written
first (Zarr writes each chunk file to a temporary name and renames it), then the chunk's
element of ``chunk_done`` is set to 1 (its own Zarr chunk, written the same way). A chunk whose
flag is 0 is computed again; a flag of 1 means every variable of the chunk is on disk. A
finished store gets consolidated metadata (so ``xarray.open_zarr(path)`` opens it without a
warning); a chunk file that cannot be decoded (a damaged disk, a truncated copy) is found by
:func:`damaged_chunks`, and the sweep computes it again.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..errors import ConfigError, OutputError
from ..io import atomic_path
from .catalogue import ERROR_CODES
from .spec import Study, key_info

__all__ = ["create_or_check", "write_chunk", "done_chunks", "open_study", "load_result",
           "damaged_chunks", "consolidate", "to_netcdf"]  # fmt: skip


def _template(study: Study):
    import dask.array as da
    import xarray as xr


    dims = study.dims
    chunks = study.chunk_shape
    coords: dict[str, Any] = {}
    for axis in study.axes:
        name, units = key_info(axis.name)
        attrs = {"long_name": name, "units": units, "spacing": axis.spacing}
        if len(axis.keys) > 1:
            attrs["keys"] = list(axis.keys)  # a tied axis: each key has this value
        coords[axis.name] = xr.Variable(axis.name, axis.values, attrs)
    if study.design is not None:
        coords["sample"] = xr.Variable("sample", np.arange(study.design.n),
                                       {"long_name": "index of the sample of the design",
                                        "units": "1"})  # fmt: skip
        for j, key in enumerate(study.design.bounds):
            name, units = key_info(key)
            coords[key] = xr.Variable("sample", study.design.samples[:, j],
                                      {"long_name": name, "units": units})  # fmt: skip
    data = {}
    for q in study.quantities:
        info = q.quantity
        extra = q.extra_dim
        qdims = dims + ((extra[0],) if extra else ())
        qshape = study.shape + ((extra[1],) if extra else ())
        qchunks = chunks + ((extra[1],) if extra else ())
        attrs = {"long_name": info.long_name, "units": info.units, "group": info.group,
                 "options": json.dumps(dict(q.options), sort_keys=True)}  # fmt: skip
        if info.flags:
            attrs["flag_values"] = list(range(len(info.flags)))
            attrs["flag_meanings"] = " ".join(info.flags)
        data[q.name] = xr.Variable(qdims, da.full(qshape, np.nan, chunks=qchunks), attrs)
    data["error"] = xr.Variable(dims, da.zeros(study.shape, dtype=np.int8, chunks=chunks), {
        "long_name": "error code of the point (0: none)", "units": "1",
        "flag_values": list(ERROR_CODES.values()), "flag_meanings": " ".join(ERROR_CODES)})
    data["chunk_done"] = xr.Variable("chunk", da.zeros(study.n_chunks, dtype=np.int8, chunks=1),
                                     {"long_name": "1 when the chunk is committed",
                                      "units": "1"})  # fmt: skip
    attrs = {
        "title": study.spec.get("title", "rollerracer study"),
        "study": _toml_text(study),
        "study_fingerprint": study.fingerprint,
        "rollerracer_version": __version__,
        "base": study.base.name,
        "chunk_shape": list(study.chunk_shape),
        "Conventions": "CF-1.8",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _toml_text(study: Study) -> str:
    return json.dumps(study.spec, sort_keys=True, default=str)


def create_or_check(study: Study, path: str | Path) -> None:
    """Create the store for ``study`` at ``path``, or check that it holds the same study.

    Raises:
        ConfigError: the store holds another study (another file, base or chunking).
        OutputError: ``path`` exists and is not a study store, or cannot be written.
    """
    import xarray as xr

    path = Path(path)
    if path.exists():
        try:
            ds = xr.open_zarr(path, consolidated=False)
        except Exception as exc:  # noqa: BLE001 (any unreadable store)
            raise OutputError(f"{str(path)!r} exists and is not a study store ({exc})") from None
        if ds.attrs.get("study_fingerprint") != study.fingerprint:
            raise ConfigError(
                f"{str(path)!r} holds another study (its file, base or chunking differ); "
                "choose another --out or delete it"
            )
        return
    if not path.parent.is_dir():
        raise OutputError(f"cannot write {str(path)!r}: folder {str(path.parent)!r} does not exist")
    template = _template(study)
    encoding = {name: {"chunks": template[name].data.chunksize} for name in template.data_vars}
    tmp = path.with_name(f".{path.name}.creating")
    if tmp.exists():
        import shutil

        shutil.rmtree(tmp)
    try:
        template.to_zarr(tmp, compute=False, consolidated=False, encoding=encoding,
                         zarr_format=3)  # fmt: skip
    except OSError as exc:
        raise OutputError(f"cannot write {str(path)!r}: {exc}") from None
    tmp.rename(path)  # the store appears whole or not at all


def write_chunk(study: Study, path: str | Path, index: int, values: dict[str, np.ndarray]) -> None:
    """Write chunk ``index`` of every variable, then mark it done (the commit)."""
    import zarr

    root = zarr.open_group(str(path), mode="r+", zarr_format=3)
    region = study.chunk_slices(index)
    for name, arr in values.items():
        target = root[name]
        target[region + (slice(None),) * (target.ndim - len(region))] = arr
    root["chunk_done"][index] = 1


def done_chunks(path: str | Path) -> np.ndarray:
    """The chunk_done flags of a store (1: committed; a flag that cannot be read counts 0)."""
    import zarr

    root = zarr.open_group(str(path), mode="r", zarr_format=3)
    flags = root["chunk_done"]
    try:
        return np.asarray(flags[:])
    except Exception:  # noqa: BLE001 (a damaged flag file: read them one by one)
        out = np.zeros(flags.shape, dtype=np.int8)
        for i in range(flags.shape[0]):
            try:
                out[i] = flags[i]
            except Exception:  # noqa: BLE001
                out[i] = 0
        return out


def damaged_chunks(study: Study, path: str | Path) -> list[int]:
    """The chunks of ``study`` whose data cannot be read back from the store at ``path``.

    Each variable is read whole; only a variable that fails is read chunk by chunk, so the
    cost on an intact store is one read of it.
    """
    import zarr

    root = zarr.open_group(str(path), mode="r", zarr_format=3)
    bad: set[int] = set()
    for name in [q.name for q in study.quantities] + ["error"]:
        arr = root[name]
        try:
            arr[...]
            continue
        except Exception:  # noqa: BLE001 (any decoding error of a chunk file)
            pass
        for i in range(study.n_chunks):
            region = study.chunk_slices(i)
            try:
                arr[region + (slice(None),) * (arr.ndim - len(region))]
            except Exception:  # noqa: BLE001
                bad.add(i)
    return sorted(bad)


def consolidate(path: str | Path) -> None:
    """Write the consolidated metadata of a finished store (idempotent)."""
    import warnings

    import zarr

    with warnings.catch_warnings():  # "not part of the Zarr format 3 specification"
        warnings.simplefilter("ignore")
        zarr.consolidate_metadata(str(path))


def open_study(path: str | Path, allow_partial: bool = False):
    """The study result at ``path`` as an xarray Dataset (lazy, dask-backed).

    Raises:
        OutputError: not a study store, or (unless ``allow_partial``) chunks still missing.
    """
    import warnings

    import xarray as xr

    path = Path(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds = xr.open_zarr(path, consolidated=False)
    except Exception as exc:  # noqa: BLE001
        raise OutputError(f"cannot open study store {str(path)!r}: {exc}") from None
    if "chunk_done" not in ds:
        raise OutputError(f"{str(path)!r} is not a rollerracer study store")
    done = np.asarray(ds["chunk_done"].values)
    if not allow_partial and not done.all():
        raise OutputError(f"study {str(path)!r} is incomplete ({int(done.sum())} of {done.size} "
                          "chunks): run the same sweep command again to finish it")  # fmt: skip
    return ds


def load_result(path: str | Path, allow_partial: bool = False):
    """The study result at ``path`` read into memory (:func:`open_study`, then ``load``).

    Raises:
        OutputError: as :func:`open_study`, or a chunk file cannot be decoded: "the store ...
            is damaged at VARIABLE ..., re-run the sweep to repair it".
    """
    import warnings

    ds = open_study(path, allow_partial=allow_partial)
    for name in ds.variables:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ds[name].variable.load()  # in place: the Dataset holds the values
        except Exception as exc:  # noqa: BLE001 (a damaged chunk file: a codec error)
            where = _damaged_where(path, name)
            raise OutputError(
                f"the store {str(path)!r} is damaged at {where} ({type(exc).__name__}: "
                f"{str(exc).splitlines()[0] if str(exc) else 'unreadable'}); re-run the same "
                "sweep command to repair it (the damaged chunks are computed again)") from None
    return ds


def _damaged_where(path: str | Path, name: str) -> str:
    """``variable 'name', chunk (i, j)`` of the first Zarr chunk of ``name`` that fails."""
    import itertools

    import zarr

    try:
        arr = zarr.open_group(str(path), mode="r", zarr_format=3)[name]
        grid = [range(-(-s // c)) for s, c in zip(arr.shape, arr.chunks, strict=True)]
        for pos in itertools.product(*grid):
            region = tuple(slice(p * c, (p + 1) * c) for p, c in zip(pos, arr.chunks,
                                                                      strict=True))
            try:
                arr[region]
            except Exception:  # noqa: BLE001
                return f"variable {name!r}, chunk {pos}"
    except Exception:  # noqa: BLE001
        pass
    return f"variable {name!r}"


def to_netcdf(ds, path: str | Path) -> Path:
    """Write a study Dataset as NetCDF 3 (xarray's scipy engine: no extra dependency),
    atomically."""

    with atomic_path(path) as tmp:
        ds.drop_vars("chunk_done").load().to_netcdf(tmp, engine="scipy")
    return Path(path)
