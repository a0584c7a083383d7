"""Results as pandas DataFrames and xarray Datasets: every column and
variable equals the raw arrays of the same result, a grid keeps its shape
and axes, the Datasets survive netCDF, and without the extras the call
names what to install."""

from __future__ import annotations

import csv
import io
import math
import pickle
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import aeroplate

pd = pytest.importorskip("pandas", reason="pandas is not installed (pip install 'aeroplate[pandas]')")
xr = pytest.importorskip("xarray", reason="xarray is not installed (pip install 'aeroplate[xarray]')")

TWO_PATCHES = """
[modes]
x = 6
y = 3
[[patch]]
x = [0.1, 0.25]
y = [0.05, 0.2]
kd = 1e5
[[patch]]
x = [0.35, 0.5]
y = [0.2, 0.35]
kd = -4e4
"""


def same(a: Any, b: Any) -> None:
    """Equal arrays, NaN where the other is NaN or None (exactly: the frames copy, they do not compute)."""
    if isinstance(b, list):
        b = [np.nan if v is None else v for v in b]
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.fixture(scope="module")
def grid(small: aeroplate.Model) -> aeroplate.StudyResult:
    """A 2 x 3 grid with the flutter search (and its convergence report) and the natural modes."""
    return aeroplate.study(
        small, {"gpl.pattern": ["X", "O"], "control.kd": [0.0, 1.5e5, 3e5]}, compute="both", threads=2
    )


@pytest.fixture(scope="module")
def points(small: aeroplate.Model) -> aeroplate.StudyResult:
    """A list of points with differing keys and one refused point."""
    pts = [{"control.kd": 1e5}, {"control.kd": 2e5, "control.ka": 0.3}, {"gpl.weight_fraction": -1.0}]
    return aeroplate.study(small, pts, threads=2)


def nc_round_trip(ds: Any, path: Path) -> Any:
    ds.to_netcdf(path, engine="h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        return back.load()


# --- StudyResult.to_pandas ------------------------------------------------------------------------------------------


def test_study_frame_columns_are_the_raw_arrays(grid: aeroplate.StudyResult, small: aeroplate.Model) -> None:
    df = grid.to_pandas()
    assert len(df) == len(grid) == 6 and df.index.name == "point" and list(df.index) == list(range(6))
    assert list(df.columns[:2]) == ["gpl.pattern", "control.kd"]
    assert df[["gpl.pattern", "control.kd"]].to_dict("records") == grid.points
    same(df["critical_mach"], grid.critical_mach)
    same(df["flutter_frequency_hz"], grid.flutter_frequency_hz)
    same(df["extrapolated_mach"], grid.extrapolated_mach)
    same(df["estimated_error"], grid.estimated_error)
    assert list(df["status"]) == grid.status == ["flutter"] * 6
    assert list(df["error"]) == [""] * 6
    results = grid.results
    assert all(r is not None and r.convergence is not None for r in results)
    same(df["critical_lambda"], [r.critical_lambda for r in results if r])
    same(
        df["previous_mach"],
        [r.convergence.previous[1] for r in results if r and r.convergence and r.convergence.previous],
    )
    same(df["order"], [r.convergence.order for r in results if r and r.convergence])
    same(df["modes_x"], [r.modes[0] for r in results if r])
    same(df["modes_y"], [r.modes[1] for r in results if r])
    # The error bar is real: a positive estimate per point, and Ma_c grows with Kd (the paper's Fig. 9).
    assert (df["estimated_error"] > 0).all()
    for pattern in ["X", "O"]:
        assert df[df["gpl.pattern"] == pattern]["critical_mach"].is_monotonic_increasing
    freqs = grid.frequencies
    n = small.dof
    assert all(f is not None and len(f) == n for f in freqs)
    for i in range(n):
        same(df[f"f{i + 1}_hz"], [f.frequency_hz[i] for f in freqs if f])
        same(df[f"omega_bar{i + 1}"], [f.omega_bar[i] for f in freqs if f])
        same(df[f"p{i + 1}"], [f.p[i] for f in freqs if f])
        same(df[f"q{i + 1}"], [f.q[i] for f in freqs if f])
    assert f"f{n + 1}_hz" not in df


def test_study_frame_of_points_and_an_error(points: aeroplate.StudyResult) -> None:
    df = points.to_pandas()
    assert list(df.columns[:3]) == ["control.kd", "control.ka", "gpl.weight_fraction"]
    same(df["control.kd"], [1e5, 2e5, np.nan])
    same(df["control.ka"], [np.nan, 0.3, np.nan])
    same(df["critical_mach"], points.critical_mach)
    assert list(df["status"]) == ["flutter", "flutter", "error"]
    errors = points.errors
    assert errors[2] is not None and "gpl.weight_fraction" in errors[2]
    assert list(df["error"]) == ["", "", errors[2]]
    assert math.isnan(df["critical_mach"][2]) and df["modes_x"][2] == 0
    assert "f1_hz" not in df  # the natural modes were not asked for


def test_frequencies_only(small: aeroplate.Model) -> None:
    st = aeroplate.study(small, {"gpl.weight_fraction": [0.0, 0.01]}, compute="frequencies")
    df = st.to_pandas()
    assert "critical_mach" not in df and "status" not in df
    f = st.frequencies[1]
    assert f is not None
    same(df["f1_hz"], [g.frequency_hz[0] for g in st.frequencies if g])
    assert df["f1_hz"][1] == f.frequency_hz[0] and df["omega_bar1"][1] == f.omega_bar[0]
    ds = st.to_xarray()
    same(ds["frequency_hz"].sel({"gpl.weight_fraction": 0.01}), f.frequency_hz)
    assert ds["frequency_hz"].dims == ("gpl.weight_fraction", "mode")
    assert list(ds["mode"].values) == list(range(1, len(f) + 1))


# --- StudyResult.to_xarray ------------------------------------------------------------------------------------------


def test_study_dataset_is_the_grid(grid: aeroplate.StudyResult, small: aeroplate.Model) -> None:
    ds = grid.to_xarray()
    assert grid.is_grid and grid.shape == (2, 3)
    assert ds["critical_mach"].dims == ("gpl.pattern", "control.kd")
    assert ds["critical_mach"].shape == grid.shape
    assert list(ds["gpl.pattern"].values) == ["X", "O"]
    same(ds["control.kd"], [0.0, 1.5e5, 3e5])
    for name in ["critical_mach", "flutter_frequency_hz", "extrapolated_mach", "estimated_error"]:
        same(ds[name], getattr(grid, name).reshape(grid.shape))
    assert ds["status"].values.tolist() == np.array(grid.status).reshape(grid.shape).tolist()
    # Each point, selected by its values, is the same model solved alone.
    for point, r in zip(grid.points, grid.results):
        assert r is not None
        at = ds.sel(point)
        assert float(at["critical_mach"]) == r.critical_mach
        assert float(at["estimated_error"]) == r.estimated_error
        alone = small.with_(**point).critical_mach()
        assert alone.critical_mach == r.critical_mach
    f = grid.frequencies[4]
    assert f is not None
    same(ds["frequency_hz"].isel({"gpl.pattern": 1, "control.kd": 1}), f.frequency_hz)
    same(ds["p"].isel({"gpl.pattern": 1, "control.kd": 1}), f.p)
    assert ds["critical_mach"].attrs["units"] == "1" and ds["frequency_hz"].attrs["units"] == "Hz"
    assert ds["flutter_frequency_hz"].attrs["units"] == "Hz"
    # The case travels with the data.
    assert ds.attrs["case"] == small.to_toml() == grid.case
    assert aeroplate.Model.from_toml_str(ds.attrs["case"]) == small


def test_three_axes_keep_their_shape(tiny: aeroplate.Model) -> None:
    axes = {"gpl.pattern": ["X", "O"], "control.kd": [0.0, 1e5, 2e5], "modes.retained": [12, 18]}
    st = aeroplate.study(tiny, axes, threads=2, convergence=False)
    ds = st.to_xarray()
    assert dict(ds["critical_mach"].sizes) == {"gpl.pattern": 2, "control.kd": 3, "modes.retained": 2}
    assert ds["modes.retained"].dtype == np.int64
    for point, mach in zip(st.points, st.critical_mach):
        assert float(ds["critical_mach"].sel(point)) == mach
    # Without a convergence report the error bar is NaN, not invented.
    assert np.isnan(ds["estimated_error"]).all() and np.isnan(st.to_pandas()["estimated_error"]).all()


def test_study_dataset_of_points(points: aeroplate.StudyResult) -> None:
    ds = points.to_xarray()
    assert not points.is_grid
    assert ds["critical_mach"].dims == ("point",)
    same(ds["point"], [0, 1, 2])
    same(ds["control.kd"], [1e5, 2e5, np.nan])
    same(ds["gpl.weight_fraction"], [np.nan, np.nan, -1.0])
    same(ds["critical_mach"], points.critical_mach)
    assert ds["status"].values.tolist() == ["flutter", "flutter", "error"]
    assert ds.attrs["study"] == "points"


def test_study_netcdf_round_trip(grid: aeroplate.StudyResult, points: aeroplate.StudyResult, tmp_path: Path) -> None:
    for name, st in [("grid", grid), ("points", points)]:
        ds = st.to_xarray()
        back = nc_round_trip(ds, tmp_path / f"{name}.nc")
        xr.testing.assert_identical(back, ds)
        assert back.attrs["case"] == st.case


def test_pickled_study_keeps_its_case_and_grid(grid: aeroplate.StudyResult) -> None:
    back = pickle.loads(pickle.dumps(grid))
    assert back.case == grid.case and back.is_grid
    xr.testing.assert_identical(back.to_xarray(), grid.to_xarray())
    # Rebuilt from the columns alone: no case, and the points on one dimension.
    bare = aeroplate.StudyResult(grid.points, grid.shape, grid.results, grid.frequencies, grid.errors)
    assert bare.case is None and not bare.is_grid
    ds = bare.to_xarray()
    assert "case" not in ds.attrs and ds["critical_mach"].dims == ("point",)
    same(ds["critical_mach"], grid.critical_mach)
    with pytest.raises(ValueError, match="shape"):
        aeroplate.StudyResult(grid.points, (7,), grid.results, grid.frequencies, grid.errors, None, True)


def test_non_scalar_values_become_text(tiny: aeroplate.Model) -> None:
    st = aeroplate.study(tiny, [{"control.kd": 1e5, "flow.angle": 0.0}], convergence=False)
    ds = st.to_xarray()
    assert ds["flow.angle"].values.tolist() == [0.0]
    from aeroplate import _frames

    assert _frames._coordinate([[0.1, 0.2], None]).tolist() == ["[0.1, 0.2]", ""]
    assert _frames._coordinate([True, False]).dtype == bool
    assert _frames._coordinate([1, 2.5]).dtype == np.float64


# --- Sweep ----------------------------------------------------------------------------------------------------------


def test_sweep_frames_are_the_raw_arrays(small: aeroplate.Model, tmp_path: Path) -> None:
    mach = np.linspace(2.0, 10.0, 9)
    s = small.sweep(mach)
    values = s.values
    nb = len(s)
    df = s.to_pandas()
    assert list(df.columns) == ["mach", "branch", "p", "q", "real", "imag", "frequency_hz", "start_mode"]
    assert len(df) == len(mach) * nb
    for k in range(len(mach)):
        for i in range(nb):
            row = df.iloc[k * nb + i]
            assert row["mach"] == mach[k] and row["branch"] == i
            assert (row["p"], row["q"]) == s.labels[i] and row["start_mode"] == s.start_mode[i]
            assert row["real"] == values[k, i].real and row["imag"] == values[k, i].imag
            assert row["frequency_hz"] == s.frequency_hz[k, i]
    ds = s.to_xarray()
    assert ds["real"].dims == ("mach", "branch") and ds["real"].shape == values.shape
    same(ds["mach"], mach)
    same(ds["real"], values.real)
    same(ds["imag"], values.imag)
    same(ds["frequency_hz"], s.frequency_hz)
    assert list(zip(ds["p"].values.tolist(), ds["q"].values.tolist())) == s.labels
    assert ds["label"].values.tolist() == [f"({p},{q})" for p, q in s.labels]
    assert ds["imag"].attrs["units"] == "1/s" and ds["frequency_hz"].attrs["units"] == "Hz"
    crossing = s.first_crossing()
    assert crossing is not None  # the small case flutters below Mach 10
    assert (ds.attrs["first_crossing_mach"], ds.attrs["first_crossing_branch"]) == crossing
    xr.testing.assert_identical(nc_round_trip(ds, tmp_path / "sweep.nc"), ds)


def test_sweep_frame_equals_the_cli_csv(cli: Path, small: aeroplate.Model, tmp_path: Path) -> None:
    case = tmp_path / "case.toml"
    case.write_text(small.to_toml())
    out = subprocess.run(
        [str(cli), "sweep", str(case), "--mach", "2:3:0.5", "--format", "csv"],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    df = small.sweep(np.array([2.0, 2.5, 3.0])).to_pandas()
    assert len(rows) == len(df)
    for row, (_, ours) in zip(rows, df.iterrows()):
        for col in ["mach", "branch", "p", "q", "real", "imag", "frequency_hz"]:
            assert float(row[col]) == ours[col], col


# --- Response -------------------------------------------------------------------------------------------------------


def test_response_frames_are_the_raw_arrays(tiny: aeroplate.Model, tmp_path: Path) -> None:
    probes = [(0.15, 0.1), (0.3, 0.2)]
    r = tiny.with_(**{"control.kd": 1e5}).response(3.0, 0.01, 101, probes=probes, coordinates=True)
    assert r.voltage is not None and r.coordinates is not None and r.velocities is not None
    df = r.to_pandas()
    assert df.index.name == "time"
    same(df.index, r.time)
    same(df["w_0.15_0.1"], r.w[0])
    same(df["w_0.3_0.2"], r.w[1])
    same(df["pressure"], r.pressure)
    same(df["voltage"], r.voltage)
    for k, (p, q) in enumerate(r.labels):
        same(df[f"r_{p}_{q}"], r.coordinates[k])
        same(df[f"r_t_{p}_{q}"], r.velocities[k])
    ds = r.to_xarray()
    assert ds["w"].dims == ("time", "probe") and ds["w"].shape == (101, 2)
    same(ds["time"], r.time)
    same(ds["w"].T, r.w)
    same(ds["x"], [0.15, 0.3])
    same(ds["y"], [0.1, 0.2])
    same(ds["pressure"], r.pressure)
    same(ds["voltage"], r.voltage)
    same(ds["coordinates"].T, r.coordinates)
    same(ds["velocities"].T, r.velocities)
    assert list(zip(ds["p"].values.tolist(), ds["q"].values.tolist())) == r.labels
    assert ds["w"].attrs["units"] == "m" and ds["voltage"].attrs["units"] == "V" and ds["time"].attrs["units"] == "s"
    assert ds.attrs["mach"] == 3.0 and ds.attrs["peak_voltage"] == r.peak_voltage
    xr.testing.assert_identical(nc_round_trip(ds, tmp_path / "response.nc"), ds)


def test_response_of_two_patches_and_in_vacuo(tmp_path: Path) -> None:
    m = aeroplate.Model.from_toml_str(TWO_PATCHES)
    r = m.response(2.5, 0.01, 51, probes=[(0.175, 0.125)])
    voltages = r.voltages
    assert r.voltage is None and voltages is not None
    df = r.to_pandas()
    assert "voltage" not in df
    same(df["voltage_1"], voltages[0])
    same(df["voltage_2"], voltages[1])
    ds = r.to_xarray()
    assert ds["voltages"].dims == ("time", "patch")
    same(ds["voltages"].T, voltages)
    assert "coordinates" not in ds and "coordinate" not in ds.dims
    xr.testing.assert_identical(nc_round_trip(ds, tmp_path / "two.nc"), ds)
    vacuo = m.response(2.5, 0.01, 11, aerodynamics=False)
    assert vacuo.mach is None and "mach" not in vacuo.to_xarray().attrs


# --- Without the extras ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("missing", ["pandas", "xarray"])
def test_a_missing_extra_is_named(missing: str, monkeypatch: pytest.MonkeyPatch, tiny: aeroplate.Model) -> None:
    st = aeroplate.study(tiny, {"control.kd": [0.0]}, convergence=False)
    s = tiny.sweep([2.0, 3.0])
    r = tiny.response(3.0, 0.001, 11)
    monkeypatch.setitem(sys.modules, missing, None)  # `import missing` now raises ImportError
    if missing == "pandas":
        for obj in (st, s, r):
            with pytest.raises(ImportError, match=r"pip install 'aeroplate\[pandas\]'"):
                obj.to_pandas()
    # xarray needs pandas too: either missing names the xarray extra.
    for obj in (st, s, r):
        with pytest.raises(ImportError, match=r"pip install 'aeroplate\[xarray\]'") as e:
            obj.to_xarray()
        assert missing in str(e.value)
