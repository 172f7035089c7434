"""HKS and HKS sample points."""
import numpy as np
import pytest

import nrg

V, F, BUMPS = nrg.bumpy_torus(bumps_around=8, bumps_across=4, samples_per_bump=6)


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_hks_shapes_and_agreement_of_the_methods():
    t = [0.1, 0.3]
    eig = nrg.hks(V, F, t, method="eigen", eigenpairs=300)
    probe = nrg.hks(V, F, t, method="probing")
    lanczos = nrg.hks(V, F, t, method="lanczos", probing={"quadrature_tolerance": 1e-9})
    contour = nrg.hks(V, F, t)  # the default
    fine = nrg.hks(V, F, t, probing={"contour_pairs": 12})
    assert eig.shape == probe.shape == lanczos.shape == contour.shape == (V.shape[0], 2)
    np.testing.assert_allclose(eig, probe, rtol=0.01)
    np.testing.assert_allclose(eig, lanczos, rtol=1e-5)
    np.testing.assert_allclose(eig, contour, rtol=1e-4)
    np.testing.assert_allclose(eig, fine, rtol=1e-7)
    one = nrg.hks(V, F, 0.3, method="eigen", eigenpairs=300)
    assert one.shape == (V.shape[0],)
    np.testing.assert_allclose(one, eig[:, 1], rtol=1e-12)
    # 'area' normalization multiplies by the surface area.
    area = nrg.validate(V, F)["area"]
    np.testing.assert_allclose(nrg.hks(V, F, 0.3, method="eigen", eigenpairs=300, normalization="area"), one * area,
                               rtol=1e-12)


def test_truncated_hks_warns():
    with pytest.warns(RuntimeWarning, match="truncated"):
        nrg.hks(V, F, 1e-5, method="eigen", eigenpairs=20)


def test_lanczos_hks_at_small_time_and_its_bad_options():
    small = nrg.hks(V, F, 1e-3, method="lanczos")
    assert np.all(np.isfinite(small)) and np.all(small > 0)
    np.testing.assert_allclose(nrg.hks(V, F, 1e-3), small, rtol=1e-3)  # the contour agrees
    # The truncated expansion misses a positive tail: the full one is larger everywhere, here by far.
    with pytest.warns(RuntimeWarning, match="truncated"):
        truncated = nrg.hks(V, F, 1e-3, method="eigen", eigenpairs=100)
    assert np.all(small > truncated)
    assert np.median(small / truncated) > 1.5
    with pytest.raises(ValueError, match="quadratureTolerance"):
        nrg.hks(V, F, 0.1, method="lanczos", probing={"quadrature_tolerance": 0})
    with pytest.raises(ValueError, match="method"):
        nrg.hks(V, F, 0.1, method="lanczoz")
    with pytest.raises(ValueError, match="contourPairs"):
        nrg.hks(V, F, 0.1, probing={"contour_pairs": 2})


def test_samples_find_the_bumps_and_match_the_cli(tmp_path, cli):
    V, F, BUMPS = nrg.bumpy_torus()  # the demo surface: 12 x 6 bumps
    s = nrg.samples(V, F)
    assert len(s["samples"]) == len(BUMPS) == 72
    assert set(BUMPS) <= set(s["samples"].tolist())
    assert s["spacing"] > 0 and s["hks"].shape == (V.shape[0],)
    assert np.all(np.diff(s["saliency"]) <= 0)
    path = tmp_path / "t.obj"
    nrg.write_mesh(str(path), V, F)
    out = tmp_path / "s.txt"
    cli("samples", path, "--out", out)
    ids = [int(x) for x in out.read_text().split("\n") if x and not x.startswith("#")]
    assert ids == s["samples"].tolist()

def test_sample_options_as_keywords_or_object():
    a = nrg.samples(V, F, suppression_radius=0.8)
    b = nrg.samples(V, F, options=nrg.HksSampleOptions(suppression_radius=0.8))
    c = nrg.samples(V, F, suppression_radius=0.8, minima=True)
    np.testing.assert_array_equal(a["samples"], b["samples"])
    assert len(c["samples"]) > len(a["samples"]) and c["is_minimum"].any()  # minima too


def test_hks_solver_options():
    base = nrg.hks(V, F, 0.3, method="eigen", eigenpairs=300)
    tight = nrg.hks(V, F, 0.3, method="eigen", eigenpairs=300, eigen={"tolerance": 1e-11})
    np.testing.assert_allclose(tight, base, rtol=1e-6)
    far = nrg.hks(V, F, 0.3, method="probing", probing=nrg.HeatKernelDiagonalOptions(separation=4.5))
    np.testing.assert_allclose(far, base, rtol=0.01)
    with pytest.raises(TypeError, match="unknown option 'sep'"):
        nrg.hks(V, F, 0.3, method="probing", probing={"sep": 4})
