"""texels() gives what `nrg texels` gives for a detected structure."""
import json

import numpy as np
import pytest

import nrg


def test_texels_of_a_bump_lattice_match_the_cli(tmp_path, cli):
    V, F, bumps = nrg.bumpy_plane(rows=3, columns=4, samples_per_bump=10)
    s = nrg.detect(V, F, samples=bumps, pattern="quad")
    t = nrg.texels(s)
    assert len(t["texels"]) == 12 and t["converged"] and t["consistent"]
    assert t["fitted_texels"] == 12 and t["outlier_pairs"] == 0 and t["relief"] > 0
    for x in t["texels"]:
        assert x["faces"] and x["scale"] == pytest.approx(1.0, abs=0.01)
        assert x["icp_residual"] < 0.01 * t["spacing"]
        M = np.array(x["transform"])
        assert M.shape == (4, 4) and np.allclose(M[3], [0, 0, 0, 1])
    assert t["base_V"].shape[1] == 3 and t["base_F"].shape[1] == 3 and t["base_F"].max() < len(t["base_V"])
    # The CLI on the same mesh and structure.
    mesh = tmp_path / "p.obj"
    nrg.write_mesh(str(mesh), V, F)
    s.write(str(tmp_path / "d"))
    cli("texels", mesh, "--structure", tmp_path / "d" / "structure.json", "--out", tmp_path / "d")
    expected = json.loads((tmp_path / "d" / "texels.json").read_text())
    for key in ("reference", "neighbours", "iterations", "converged", "consistent", "fitted_texels", "base_texel"):
        assert t[key] == expected[key], key
    for a, b in zip(t["texels"], expected["texels"]):
        assert a["faces"] == b["faces"] and a["centre"] == b["centre"]
        np.testing.assert_allclose(a["transform"], b["transform"], atol=1e-12)


def test_texel_options_and_errors():
    V, F, bumps = nrg.bumpy_plane(rows=2, columns=3, samples_per_bump=8)
    s = nrg.detect(V, F, samples=bumps, pattern="quad")
    rigid = nrg.texels(s, icp={"scale": False}, max_iterations=2)
    assert all(x["scale"] == 1.0 and not x["scale_estimated"] for x in rigid["texels"])
    assert nrg.TexelOptions().fit_tolerance == 0.1 and nrg.SimilarityIcpOptions().stall_iterations == 8
    with pytest.raises(nrg.InvalidInputError):
        nrg.texels(s, fit_tolerance=0.0)
    with pytest.raises(TypeError, match="unknown option 'radius'"):
        nrg.texels(s, radius=1.0)
    empty = nrg.detect(V, F, samples=bumps[:3], max_distance=1e-3, max_iterations=1)
    with pytest.raises(nrg.InvalidInputError, match="need a structure"):
        nrg.texels(empty)


def test_synthetic_pattern_gives_its_truth_and_detects():
    p = nrg.synthetic_pattern(genus=1, pattern="quad", refinement=8, seed=3)
    assert p["pattern"] == "quad" and p["genus"] == 1 and len(p["location_points"]) == 64
    assert p["V"].shape == (p["vertices"], 3) and p["F"].shape == (p["faces"], 3)
    assert sorted(p["samples"]) == sorted(p["location_points"])
    s = nrg.detect(p["V"], p["F"], samples=p["samples"], pattern="quad")
    found = {tuple(sorted(x["corners"])) for x in s.patches}
    truth = {tuple(sorted(c)) for c in p["patches"]}
    assert len(found & truth) >= 0.95 * len(truth)
    with pytest.raises(nrg.InvalidInputError, match="genus"):
        nrg.synthetic_pattern(genus=4)
    with pytest.raises(nrg.InvalidInputError, match="pattern"):
        nrg.synthetic_pattern(pattern="hex")
