"""Exact geodesics: analytic truth on a plane, invariants, the bound, paths, and the CLI's answer."""
import numpy as np
import pytest

import nrg


def grid(n=20, size=1.0):
    xs = np.linspace(0.0, size, n + 1)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    V = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    F = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F


def test_plane_distances_are_euclidean():
    V, F = grid()
    for s in (0, 55, 220):
        d = nrg.geodesic_distance(V, F, s)
        np.testing.assert_allclose(d, np.linalg.norm(V - V[s], axis=1), atol=1e-12)


def test_symmetry_and_bound():
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    a, b = 3, 200
    da = nrg.geodesic_distance(V, F, a)
    db = nrg.geodesic_distance(V, F, b)
    assert da[b] == pytest.approx(db[a], rel=1e-12)
    bounded = nrg.geodesic_distance(V, F, a, max_distance=0.4)
    inside = da <= 0.4 - 1e-12
    np.testing.assert_allclose(bounded[inside], da[inside], rtol=1e-12)
    assert np.all(np.isinf(bounded[da > 0.4 + 1e-12]))
    # Several sources: the distance to the nearest.
    both = nrg.geodesic_distance(V, F, [a, b])
    np.testing.assert_allclose(both, np.minimum(da, db), rtol=1e-12, atol=1e-15)


def test_path_length_is_the_distance():
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    d = nrg.geodesic_distance(V, F, 3)
    p = nrg.geodesic_path(V, F, 3, 200)
    assert p["length"] == pytest.approx(d[200], rel=1e-12)
    pts = p["points"]
    assert pts.shape[1] == 3 and len(p["kinds"]) == len(pts) == len(p["elements"])
    np.testing.assert_array_equal(pts[0], V[3])
    np.testing.assert_array_equal(pts[-1], V[200])
    assert p["kinds"][0] == p["kinds"][-1] == "vertex"
    polyline = np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()
    assert polyline == pytest.approx(p["length"], rel=1e-9)
    for end in ("source", "target"):
        assert np.linalg.norm(p[end]["tangent"]) == pytest.approx(1.0)
        assert 0 <= p[end]["polar_angle"] < p[end]["angle_sum"]
    for kind, el, t in zip(p["kinds"], p["elements"], p["t"]):
        if kind == "edge":
            assert len(el) == 2 and 0 <= t <= 1
        else:
            assert np.isnan(t)
    with pytest.raises(nrg.InvalidInputError, match="not reachable"):
        nrg.geodesic_path(V, F, 3, 200, max_distance=0.01)


def test_same_distances_as_the_cli(tmp_path, cli):
    V, F, _ = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    path = tmp_path / "t.obj"
    nrg.write_mesh(str(path), V, F)
    text = cli("geodesic", path, "--source", 17, "--max-distance", 0.5)
    expected = np.array([float(x) for x in text.split()])
    np.testing.assert_array_equal(nrg.geodesic_distance(V, F, 17, max_distance=0.5), expected)
