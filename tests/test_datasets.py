import json

import numpy as np
import pytest
import xarray as xr

from rollnoise import datasets


def _labelled(ds):
    for v in ds.data_vars:
        ds[v].attrs.update(units="1", long_name=v)
    return ds


def test_complex_and_sparse_pattern_round_trip_bit_identical(tmp_path):
    rng = np.random.default_rng(1)
    ds = _labelled(xr.Dataset({
        "row": ("nnz", rng.integers(0, 1000, 500)),
        "col": ("nnz", rng.integers(0, 1000, 500)),
        "K": ("nnz", rng.standard_normal(500)),
        "H": (("n", "f"), rng.standard_normal((3, 7)) + 1j * rng.standard_normal((3, 7))),
    }, coords={"n": [0, 1, 2]}))
    path = datasets.write(ds, tmp_path / "x.nc", config_slice={"a": 1}, inputs=())
    back = datasets.read(path)
    for v in ds.data_vars:
        assert back[v].dtype == ds[v].dtype
        np.testing.assert_array_equal(back[v].values, ds[v].values)
    # plain xarray reads it too
    with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as plain:
        np.testing.assert_array_equal(plain["H"].values, ds["H"].values)


def test_a_variable_whose_encoding_declines_zlib_is_stored_uncompressed(tmp_path):
    import netCDF4

    rng = np.random.default_rng(2)
    values = rng.standard_normal((40, 50)) + 1j * rng.standard_normal((40, 50))
    ds = _labelled(xr.Dataset({"plain": (("a", "b"), values), "packed": (("a", "b"), values)}))
    ds["plain"].encoding["zlib"] = False
    path = datasets.write(ds, tmp_path / "x.nc")
    with netCDF4.Dataset(path) as nc:
        assert not nc["plain"].filters()["zlib"]
        assert nc["packed"].filters()["zlib"]
    back = datasets.read(path)
    for v in ("plain", "packed"):
        np.testing.assert_array_equal(back[v].values, values)


def test_provenance_attributes(tmp_path):
    src = tmp_path / "in.txt"
    src.write_text("hello")
    ds = _labelled(xr.Dataset({"a": ("x", np.arange(3.0))}))
    back = datasets.read(datasets.write(ds, tmp_path / "p.nc", {"b": [1, 2]}, [src]))
    for key in datasets.PROVENANCE_KEYS:
        assert key in back.attrs, key
    assert json.loads(back.attrs["config_slice"]) == {"b": [1, 2]}
    assert json.loads(back.attrs["inputs"])[0]["sha256"] == datasets.sha256_file(src)


def test_unlabelled_variable_is_refused_and_nothing_written(tmp_path):
    ds = xr.Dataset({"a": ("x", np.arange(3.0))})
    with pytest.raises(ValueError, match="units"):
        datasets.write(ds, tmp_path / "bad.nc")
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_no_file(tmp_path):
    ds = _labelled(xr.Dataset({"a": ("x", np.array([object(), object()]))}))
    with pytest.raises((TypeError, ValueError)):
        datasets.write(ds, tmp_path / "obj.nc")
    assert list(tmp_path.iterdir()) == []


def test_written_file_is_world_readable(tmp_path):
    ds = _labelled(xr.Dataset({"a": ("x", np.arange(3.0))}))
    path = datasets.write(ds, tmp_path / "perm.nc")
    assert path.stat().st_mode & 0o044 == 0o044


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, complex(0, np.nan)])
def test_non_finite_values_are_refused_naming_variable_and_file(tmp_path, bad):
    values = np.arange(4.0) if not isinstance(bad, complex) else np.arange(4.0) + 0j
    values[2] = bad
    ds = _labelled(xr.Dataset({"fine": ("x", np.arange(4.0)), "broken": ("x", values)}))
    with pytest.raises(ValueError) as err:
        datasets.write(ds, tmp_path / "nan.nc")
    message = str(err.value)
    assert str(tmp_path / "nan.nc") in message and "broken (1 of 4 values)" in message
    assert "fine" not in message and datasets.MISSING_MEANING in message
    assert list(tmp_path.iterdir()) == []


def test_non_finite_coordinate_is_refused(tmp_path):
    ds = _labelled(xr.Dataset({"a": ("x", np.arange(2.0))}, coords={"x": [0.0, np.nan]}))
    with pytest.raises(ValueError, match=r"NaN or inf in x \(1 of 2"):
        datasets.write(ds, tmp_path / "c.nc")


def test_declared_missing_values_are_written(tmp_path):
    ds = _labelled(xr.Dataset({"a": ("x", np.array([1.0, np.nan]))}))
    ds["a"].attrs[datasets.MISSING_MEANING] = "NaN: not computed (no mode in this band)"
    back = datasets.read(datasets.write(ds, tmp_path / "ok.nc"))
    np.testing.assert_array_equal(back["a"].values, ds["a"].values)
    assert back["a"].attrs[datasets.MISSING_MEANING].startswith("NaN")
