"""Trajectory: immutability, columns, CSV and NetCDF round trips, file-type errors."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from rollerracer import Fourier, Harmonic, InvalidParameterError, OutputError, ReducedParams
from rollerracer.presets import preset
from rollerracer.trajectory import (
    COLUMNS,
    REQUIRED_COLUMNS,
    WHEEL_COLUMNS,
    Event,
    Trajectory,
    csv_metadata,
    load_csv,
)

PARAMS = ReducedParams(J1=30, J2=3, M=3, c1=2, c2=1, delta=2, eps=1)


def make(n=7, wheels=False, control=None, **changes):
    rng = np.random.default_rng(1)
    columns = {name: rng.normal(size=n) * 10.0 ** rng.integers(-8, 8) for name in REQUIRED_COLUMNS}
    columns["t"] = np.linspace(0.0, 3.0, n)
    if wheels:
        columns.update({name: rng.normal(size=n) for name in WHEEL_COLUMNS})
    meta = dict(
        params=PARAMS,
        control=control or Harmonic(alpha=1 / 3, Omega=1.0),
        engine="ode",
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        nfev=123,
    )
    return Trajectory(**{**columns, **meta, **changes})


def test_columns_are_read_only_copies():
    source = np.linspace(0, 1, 7)
    traj = make(v1=source)
    source[0] = 99.0
    assert traj.v1[0] == 0.0
    with pytest.raises(ValueError):
        traj.v1[0] = 1.0
    assert traj.columns == REQUIRED_COLUMNS and len(traj) == 7
    assert traj.phi11 is None


def test_wheel_columns_present_when_given():
    traj = make(wheels=True)
    assert traj.columns == REQUIRED_COLUMNS + WHEEL_COLUMNS
    with pytest.raises(InvalidParameterError, match="all or none, got only phi11"):
        make(phi11=np.zeros(7))


def test_lengths_and_shapes_are_checked():
    with pytest.raises(InvalidParameterError, match="column x has 6 values, expected 7"):
        make(x=np.zeros(6))
    with pytest.raises(InvalidParameterError, match=r"column y must be 1-D.*\(7, 1\)"):
        make(y=np.zeros((7, 1)))


@pytest.mark.parametrize("wheels", [False, True])
def test_csv_round_trip_is_exact(tmp_path, wheels):
    traj = make(wheels=wheels)
    path = traj.to_csv(tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    header = next(line for line in lines if not line.startswith("#"))
    assert header == ",".join(traj.columns)
    data = load_csv(path)
    assert tuple(data) == traj.columns
    for name in traj.columns:
        np.testing.assert_array_equal(data[name], getattr(traj, name))  # %.17g is lossless


def test_to_xarray():
    traj = make(control=Fourier(Omega=2.0, cos=(0.1,), sin=(0.2, 0.3)))
    ds = traj.to_xarray()
    assert list(ds.coords) == ["t"] and set(ds.data_vars) == set(traj.columns) - {"t"}
    np.testing.assert_array_equal(ds["v1"].values, traj.v1)
    assert ds.attrs["J1"] == 30.0 and ds.attrs["engine"] == "ode" and ds.attrs["nfev"] == 123
    assert ds.attrs["control_kind"] == "fourier" and ds.attrs["control_sin"] == "[0.2, 0.3]"
    assert "n1" in ds["lambda1"].attrs["long_name"]


def test_netcdf_round_trip(tmp_path):
    import xarray as xr

    traj = make(wheels=True)
    path = traj.save(tmp_path / "t.nc")
    with xr.open_dataset(path, engine="scipy") as ds:
        for name in traj.columns:
            np.testing.assert_array_equal(ds[name].values, getattr(traj, name))
        assert ds.attrs["control_alpha"] == 1 / 3 and ds.attrs["method"] == "DOP853"
    assert os.listdir(tmp_path) == ["t.nc"]


def test_save_rejects_unknown_suffix_quoting_it(tmp_path):
    with pytest.raises(OutputError, match=r"unknown file type '\.txt'"):
        make().save(tmp_path / "t.txt")
    assert os.listdir(tmp_path) == []


def test_save_into_missing_folder(tmp_path):
    with pytest.raises(OutputError, match="does not exist"):
        make().save(tmp_path / "no" / "t.csv")
    assert os.listdir(tmp_path) == []


def test_points_uses_the_run_geometry():
    traj = make()
    pts = traj.points()
    np.testing.assert_allclose(np.linalg.norm(pts.C1 - pts.P, axis=1), PARAMS.c1)
    np.testing.assert_allclose(np.linalg.norm(pts.C2 - pts.P, axis=1), PARAMS.c2)


#: units every column must carry, by its meaning (independent of the registry's table)
EXPECTED_UNITS = {"t": "1", "phi": "rad", "dphi": "rad/1", "v1": "1", "v2": "1",
                  "omega": "rad/1", "psi": "rad", "x": "1", "y": "1", "lambda1": "1",
                  "lambda2": "1", "phi11": "rad", "phi12": "rad", "phi21": "rad",
                  "phi22": "rad"}


def _labelled_run():
    p = preset("fig3").with_overrides({"alpha": 0.5, "k1": 0.1, "v1_0": 0.25, "psi_0": 0.5})
    traj = make(wheels=True, control=p.control, params=p.params,
                v1=np.linspace(0.25, 1, 7), psi=np.linspace(0.5, 2, 7))  # fmt: skip
    return p, traj.with_provenance(p)


def test_netcdf_describes_itself(tmp_path):
    import xarray as xr

    p, traj = _labelled_run()
    path = traj.to_netcdf(tmp_path / "t.nc")
    with xr.open_dataset(path, engine="scipy") as ds:
        for name in traj.columns:
            assert ds[name].attrs["units"] == EXPECTED_UNITS[name], name
            assert ds[name].attrs["long_name"]
        attrs = ds.attrs
    assert attrs["provenance"] == "custom, from fig3 with k1=0.1, alpha=0.5, v1_0=0.25, psi_0=0.5"
    assert attrs["k1"] == 0.1 and attrs["control_alpha"] == 0.5
    assert attrs["v1_0"] == 0.25 and attrs["psi_0"] == 0.5 and attrs["t_0"] == 0.0
    units = json.loads(attrs["parameter_units"])
    assert units["J1"] == "1" and units["control_alpha"] == "rad" and units["psi_0"] == "rad"
    assert "dimensionless" in attrs["units_note"]


def test_provenance_of_an_unchanged_preset_and_of_a_bare_run(tmp_path):
    p = preset("fig5")
    traj = make(params=p.params, control=p.control).with_provenance(p)
    assert traj.metadata()["provenance"] == "preset fig5"
    bare = make().metadata()["provenance"]
    assert bare.startswith("custom") and "no preset" in bare


def test_csv_metadata_is_read_by_pandas_and_by_the_loader(tmp_path):
    pd = pytest.importorskip("pandas")
    p, traj = _labelled_run()
    path = traj.to_csv(tmp_path / "t.csv")
    table = pd.read_csv(path, comment="#")
    assert tuple(table.columns) == traj.columns
    np.testing.assert_array_equal(table["v1"].to_numpy(), traj.v1)
    meta = csv_metadata(path)
    assert meta["provenance"] == traj.metadata()["provenance"]
    assert meta["units"] == {c: EXPECTED_UNITS[c] for c in traj.columns}
    assert meta["control_alpha"] == 0.5 and meta["v1_0"] == 0.25
    for key, value in traj.metadata().items():
        assert meta[key] == value, key
    np.testing.assert_array_equal(load_csv(path)["psi"], traj.psi)


def test_old_csv_without_metadata_still_loads(tmp_path):
    path = tmp_path / "old.csv"
    path.write_text("t,v1\n0,1\n0.5,2\n")
    assert load_csv(path)["v1"].tolist() == [1.0, 2.0]
    assert csv_metadata(path) == {}


def test_every_registered_column_has_units():
    assert all(column.units for column in COLUMNS.values())


# --- events and stats ----------------------------------------------------------------------

EVENTS = (
    Event(2.5, "skid_stop", {"pair": 1, "mode": [False, False]}),
    Event(1.0, "skid_start", {"pair": 1, "mode": [True, False]}),
)


def test_events_are_sorted_and_frozen():
    traj = make(events=EVENTS)
    assert [e.t for e in traj.events] == [1.0, 2.5]
    assert traj.events_of("skid_stop") == (EVENTS[0],)
    with pytest.raises(TypeError):
        traj.events[0].detail["pair"] = 2  # read-only mapping


def test_an_unknown_event_kind_is_refused_quoting_it():
    with pytest.raises(InvalidParameterError, match="got 'skid'"):
        Event(0.0, "skid")
    with pytest.raises(InvalidParameterError, match="events must be Event objects"):
        make(events=[(0.0, "turn")])


def test_stats_hold_the_engine_and_the_attributes_read_them():
    traj = make(stats={"steps": 10, "budget": {"max_steps": 50}})
    assert (traj.engine, traj.method, traj.rtol, traj.atol, traj.nfev) == (
        "ode", "DOP853", 1e-10, 1e-12, 123)
    assert traj.stats["steps"] == 10 and traj.stats["engine"] == "ode"
    with pytest.raises(TypeError):
        traj.stats["steps"] = 11
    # the keywords may come inside stats alone
    bare = make(engine=None, method=None, stats={"engine": "x", "method": "y"}, nfev=None)
    assert bare.engine == "x" and bare.nfev == 0
    with pytest.raises(InvalidParameterError, match="needs its engine"):
        make(engine=None)


def test_replace_keeps_events_and_stats_and_changes_an_attribute():
    traj = make(events=EVENTS, stats={"steps": 10})
    other = traj.replace(nfev=5)
    assert other.nfev == 5 and other.stats["steps"] == 10 and other.events == traj.events


def test_events_and_stats_go_into_netcdf_and_csv_as_json(tmp_path):
    import xarray as xr

    traj = make(events=EVENTS, stats={"steps": 10, "budget": {"max_steps": 50}})
    with xr.open_dataset(traj.to_netcdf(tmp_path / "t.nc"), engine="scipy") as ds:
        events = json.loads(ds.attrs["events"])
        stats = json.loads(ds.attrs["stats"])
    assert tuple(Event.from_dict(e) for e in events) == traj.events
    assert stats["budget"] == {"max_steps": 50} and stats["steps"] == 10
    meta = csv_metadata(traj.to_csv(tmp_path / "t.csv"))
    assert tuple(Event.from_dict(e) for e in json.loads(meta["events"])) == traj.events
    assert json.loads(meta["stats"])["engine"] == "ode"


def test_trajectory_holds_no_physics():
    """The kinematic columns are built by the engines (engines/columns.py); trajectory.py
    imports no model and has no from_states."""
    import ast
    import inspect

    import rollerracer.trajectory as module

    tree = ast.parse(inspect.getsource(module))
    imported = [node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)]
    assert not any(name.startswith("model") or ".model" in name for name in imported)
    assert not hasattr(Trajectory, "from_states")
