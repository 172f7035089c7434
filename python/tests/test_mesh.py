"""read_mesh, write_mesh and validate against the command line's `nrg info`."""
import numpy as np
import pytest

import nrg


def test_write_read_round_trip_is_exact(tmp_path):
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    for ext in ("obj", "ply", "off"):
        path = tmp_path / f"torus.{ext}"
        nrg.write_mesh(str(path), V, F)
        V2, F2 = nrg.read_mesh(str(path))
        assert V2.dtype == np.float64 and V2.shape == V.shape
        assert F2.dtype == np.int32 and F2.shape == F.shape
        np.testing.assert_array_equal(V2, V)  # 17 significant digits: doubles round-trip
        np.testing.assert_array_equal(F2, F)


def test_read_mesh_agrees_with_nrg_info(tmp_path, cli_json):
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    path = tmp_path / "torus.obj"
    nrg.write_mesh(str(path), V, F)
    info = cli_json("info", path)
    V2, F2 = nrg.read_mesh(str(path))
    report = nrg.validate(V2, F2)
    assert info["vertices"] == V2.shape[0] == report["vertices"]
    assert info["faces"] == F2.shape[0] == report["faces"]
    for key in ("valid", "edges", "components", "boundary_loops", "genus", "euler_characteristic"):
        assert report[key] == info[key], key
    assert report["genus"] == 1
    for key in ("area", "mean_edge_length"):
        assert report[key] == pytest.approx(info[key], rel=1e-12), key


def test_real_mesh_agrees_with_nrg_info(data_dir, cli_json):
    path = data_dir / "fertility.off"
    info = cli_json("info", path)
    V, F = nrg.read_mesh(str(path))
    report = nrg.validate(V, F)
    assert (V.shape[0], F.shape[0]) == (info["vertices"], info["faces"])
    assert report["genus"] == info["genus"] == 4
    assert report["area"] == pytest.approx(info["area"], rel=1e-12)


def test_validate_reports_instead_of_raising():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [np.nan, 0, 1]], dtype=float)
    F = np.array([[0, 1, 2], [0, 2, 3]])
    report = nrg.validate(V, F)
    assert not report["valid"]
    codes = {f["code"]: f for f in report["findings"]}
    assert codes["non_finite_coordinate"]["severity"] == "error"
    assert codes["non_finite_coordinate"]["elements"] == [3]


def test_isolated_vertices_keep_input_ids():
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    # An isolated vertex in front: every id of the input shifts by one.
    V1 = np.vstack([[[9.0, 9.0, 9.0]], V])
    F1 = F + 1
    report = nrg.validate(V1, F1)
    assert report["valid"] and any(f["code"] == "isolated_vertices" for f in report["findings"])
    d0 = nrg.geodesic_distance(V, F, 5, max_distance=0.5)
    d1 = nrg.geodesic_distance(V1, F1, 6, max_distance=0.5)
    assert d1.shape == (V1.shape[0],) and np.isinf(d1[0])
    np.testing.assert_array_equal(d1[1:], d0)
