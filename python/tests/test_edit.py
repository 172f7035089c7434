"""edit_replace(), edit_swap() and edit_remove_row() do what `nrg edit` does."""
import numpy as np
import pytest

import nrg


def _lattice(**kw):
    V, F, bumps = nrg.bumpy_plane(rows=3, columns=4, samples_per_bump=10, **kw)
    s = nrg.detect(V, F, samples=bumps, pattern="quad")
    return V, F, bumps, s, nrg.texels(s)


def _boundary_height(t):
    V, F = t["base_V"], t["base_F"]
    edges = {}
    for f in F:
        for k in range(3):
            e = tuple(sorted((int(f[k]), int(f[(k + 1) % 3]))))
            edges[e] = edges.get(e, 0) + 1
    rim = {v for e, n in edges.items() if n == 1 for v in e}
    return max(V[v, 2] for v in rim)


def test_replace_carries_a_taller_bump_to_every_texel(tmp_path, cli):
    V, F, bumps, s, t = _lattice()
    z0 = _boundary_height(t)
    taller = t["base_V"].copy()
    taller[:, 2] += np.maximum(0.0, taller[:, 2] - z0)
    r = nrg.edit_replace(s, t, taller)
    assert r["edited_texels"] == 12 and r["self_intersections"] == 0
    np.testing.assert_array_equal(r["F"], F)
    np.testing.assert_allclose(r["V"][bumps, 2], 0.5 - z0, atol=0.01)
    # The same as the CLI on the same files.
    mesh, new = tmp_path / "p.obj", tmp_path / "new.obj"
    nrg.write_mesh(str(mesh), V, F)
    s.write(str(tmp_path / "d"))
    cli("texels", mesh, "--structure", tmp_path / "d" / "structure.json", "--out", tmp_path / "d")
    nrg.write_mesh(str(new), taller, t["base_F"])
    cli("edit", "replace", mesh, "--texels", tmp_path / "d", "--with", new, "--out", tmp_path / "e.ply")
    W, _ = nrg.read_mesh(str(tmp_path / "e.ply"))
    np.testing.assert_allclose(W, r["V"], atol=1e-9)
    # The identity edit, and a new base of another connectivity (resampled).
    np.testing.assert_allclose(nrg.edit_replace(s, t, t["base_V"])["V"], V, atol=1e-9)
    assert nrg.edit_replace(s, t, taller, t["base_F"])["edited_texels"] == 12
    with pytest.raises(nrg.InvalidInputError):
        nrg.edit_replace(s, t, taller[:-1])


def test_swap_and_remove_row():
    _, _, bumps_a, a, ta = _lattice()
    _, _, bumps_b, b, tb = _lattice(spacing=1.2, bump_height=0.144, bump_width=0.2)
    ra, rb = nrg.edit_swap(a, ta, b, tb)
    np.testing.assert_allclose(ra["V"][bumps_a, 2], 0.116, atol=0.005)
    np.testing.assert_allclose(rb["V"][bumps_b, 2], 0.303, atol=0.006)
    V, F, bumps = nrg.bumpy_torus()
    s = nrg.detect(V, F, samples=bumps, pattern="quad")
    t = nrg.texels(s)
    ring = [q for p, q in t["neighbours"] if p == 0] + [p for p, q in t["neighbours"] if q == 0]
    removed = 0
    for q in ring:
        try:
            r = nrg.edit_remove_row(s, t, 0, q)
        except nrg.InvalidInputError as e:
            assert "does not repeat" in str(e)
            continue
        removed += 1
        assert r["closure"] == "bent" and len(r["row"]) == 6 and r["self_intersections"] == 0
        assert len(r["V"]) < len(V)
    assert removed == 2
