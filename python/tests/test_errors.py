"""Bad arrays, ids, options and files raise the right exceptions, with the C++ message."""
import threading

import numpy as np
import pytest

import nrg

V, F, BUMPS = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)


def test_exception_hierarchy():
    assert issubclass(nrg.InvalidInputError, ValueError) and issubclass(nrg.InvalidInputError, nrg.Error)
    assert issubclass(nrg.TopologyError, nrg.InvalidInputError)
    assert issubclass(nrg.IoError, OSError) and issubclass(nrg.IoError, nrg.Error)
    assert issubclass(nrg.SolverError, RuntimeError) and issubclass(nrg.SolverError, nrg.Error)


@pytest.mark.parametrize("fn", [
    lambda V, F: nrg.geodesic_distance(V, F, 0),
    lambda V, F: nrg.hks(V, F, 0.01),
    lambda V, F: nrg.detect(V, F, samples=[0, 1, 2]),
    lambda V, F: nrg.validate(V, F),
])
def test_wrong_shape(fn):
    with pytest.raises(nrg.InvalidInputError, match=r"V must have shape \(n, 3\), one row per vertex; got shape \(384, 2\)"):
        fn(V[:, :2], F)
    with pytest.raises(nrg.InvalidInputError, match="F must have shape"):
        fn(V, F.reshape(-1))
    with pytest.raises(ValueError):  # InvalidInputError is a ValueError
        fn(V, F[:, :2])


def test_wrong_dtype():
    with pytest.raises(TypeError, match="F must be an integer array"):
        nrg.geodesic_distance(V, F.astype(np.float64), 0)
    with pytest.raises(TypeError, match="V must be a real array"):
        nrg.geodesic_distance(V.astype(str), F, 0)
    with pytest.raises(TypeError, match="V must be a real array"):
        nrg.validate(V.astype(complex), F)
    with pytest.raises(TypeError):
        nrg.geodesic_distance(None, F, 0)
    # Other real and integer dtypes convert.
    d = nrg.geodesic_distance(V.astype(np.float32), F.astype(np.int64), 0, max_distance=0.2)
    assert d[0] == 0 and np.isinf(d).any()


def test_nan_coordinates():
    bad = V.copy()
    bad[7, 1] = np.nan
    with pytest.raises(nrg.InvalidInputError, match="NaN or infinite coordinates"):
        nrg.geodesic_distance(bad, F, 0)
    bad[7, 1] = np.inf
    with pytest.raises(nrg.InvalidInputError, match="NaN or infinite coordinates"):
        nrg.detect(bad, F, samples=BUMPS)


def test_out_of_range_index():
    bad = F.copy()
    bad[3, 2] = V.shape[0]
    with pytest.raises(nrg.InvalidInputError, match="face 3 refers to vertex 384 of 384"):
        nrg.hks(V, bad, 0.01)
    bad[3, 2] = -1
    with pytest.raises(nrg.InvalidInputError, match="do not exist"):
        nrg.geodesic_distance(V, bad, 0)
    bad = bad.astype(np.int64)
    bad[3, 2] = 2**40
    with pytest.raises(nrg.InvalidInputError, match="out of range"):
        nrg.geodesic_distance(V, bad, 0)


def test_bad_vertex_ids():
    with pytest.raises(nrg.InvalidInputError, match="source vertex 384 is not a vertex"):
        nrg.geodesic_distance(V, F, V.shape[0])
    with pytest.raises(nrg.InvalidInputError, match="target vertex -1"):
        nrg.geodesic_path(V, F, 0, -1)
    with pytest.raises(nrg.InvalidInputError, match="listed twice"):
        nrg.detect(V, F, samples=[BUMPS[0], BUMPS[1], BUMPS[0]])
    with pytest.raises(TypeError, match="integer vertex ids"):
        nrg.detect(V, F, samples=[0.5, 1.5, 2.5])


def test_topology_error():
    # Three triangles on one edge: non-manifold.
    Vn = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    Fn = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(nrg.TopologyError, match="non-manifold"):
        nrg.geodesic_distance(Vn, Fn, 0)


def test_bad_options():
    with pytest.raises(TypeError, match="unknown option 'patern'"):
        nrg.detect(V, F, samples=BUMPS, patern="tri")
    with pytest.raises(nrg.InvalidInputError, match="pattern must be one of 'auto', 'tri', 'quad'"):
        nrg.detect(V, F, samples=BUMPS, pattern="hex")
    with pytest.raises(TypeError, match="unknown option 'sigma'"):
        nrg.detect(V, F, samples=BUMPS, patch={"sigma": 1})
    with pytest.raises(nrg.InvalidInputError):
        nrg.detect(V, F, samples=BUMPS, max_iterations=0)
    with pytest.raises(nrg.InvalidInputError, match="max_distance must be positive"):
        nrg.geodesic_distance(V, F, 0, max_distance=-1.0)
    with pytest.raises(nrg.InvalidInputError, match="method must be"):
        nrg.hks(V, F, 0.01, method="exact")


def test_io_error(tmp_path):
    with pytest.raises(nrg.IoError) as e:
        nrg.read_mesh(str(tmp_path / "missing.obj"))
    assert isinstance(e.value, OSError) and "missing.obj" in str(e.value)
    bad = tmp_path / "garbage.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(nrg.InvalidInputError):
        nrg.read_mesh(str(bad))
    with pytest.raises(nrg.IoError):
        nrg.write_mesh(str(tmp_path / "no" / "such" / "dir" / "x.obj"), V, F)


def test_errors_in_threads_are_raised_in_their_thread():
    errors = []

    def run():
        try:
            nrg.geodesic_distance(V, F, -5)
        except nrg.InvalidInputError as e:
            errors.append(str(e))

    threads = [threading.Thread(target=run) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(errors) == 4


def test_array_like_inputs():
    # Lists, Fortran order, non-contiguous views and unsigned ids are all arrays.
    ref = nrg.geodesic_distance(V, F, 0, max_distance=0.3)
    np.testing.assert_array_equal(nrg.geodesic_distance(V.tolist(), F.tolist(), 0, max_distance=0.3), ref)
    np.testing.assert_array_equal(nrg.geodesic_distance(np.asfortranarray(V), F.astype(np.uint32), 0, max_distance=0.3), ref)
    strided = np.hstack([V, np.zeros_like(V)])[:, :3]  # a non-contiguous view of the same numbers
    assert not strided.flags["C_CONTIGUOUS"]
    np.testing.assert_array_equal(nrg.geodesic_distance(strided, F, 0, max_distance=0.3), ref)
    np.testing.assert_array_equal(nrg.geodesic_distance(V, F, np.int64(0), max_distance=0.3), ref)


def test_bad_ids_and_ragged_input():
    with pytest.raises(TypeError, match="ragged"):
        nrg.geodesic_distance(V, F, [[0, 1], [2]])
    with pytest.raises(TypeError, match="ragged"):
        nrg.detect(V, F, samples=[[0, 1], [2]])
    with pytest.raises(TypeError):
        nrg.geodesic_distance([[0, 0, 0], [1, 0]], F, 0)
    with pytest.raises(TypeError, match="not a bool"):
        nrg.geodesic_distance(V, F, True)
    with pytest.raises(TypeError, match="integer vertex id"):
        nrg.geodesic_path(V, F, 0, 1.0)
    with pytest.raises(nrg.InvalidInputError, match="out of range"):
        nrg.geodesic_distance(V, F, 2**70)
    with pytest.raises(nrg.InvalidInputError, match="out of range"):
        nrg.geodesic_distance(V, F, np.array([2**64 - 1], dtype=np.uint64))
    big = F.astype(np.uint64)
    big[0, 0] = 2**64 - 5
    with pytest.raises(nrg.InvalidInputError, match="id 18446744073709551611 is out of range"):
        nrg.validate(V, big)
    with pytest.raises(nrg.InvalidInputError, match="samples is empty"):
        nrg.detect(V, F, samples=[])
    with pytest.raises(nrg.InvalidInputError, match="must be one-dimensional"):
        nrg.detect(V, F, samples=np.array([BUMPS, BUMPS]))
    with pytest.raises(nrg.InvalidInputError, match="shape"):
        nrg.validate(np.zeros((0, 2)), F)


def test_bad_scalars():
    with pytest.raises(TypeError, match="max_distance must be a number"):
        nrg.geodesic_distance(V, F, 0, max_distance="1")
    with pytest.raises(TypeError, match="t must be a number"):
        nrg.hks(V, F, "abc")
    with pytest.raises(nrg.InvalidInputError, match="1-D"):
        nrg.hks(V, F, [[0.1, 0.2]])
    assert nrg.hks(V, F, np.array(0.3), eigenpairs=300).shape == (V.shape[0],)  # a 0-d array is one time
    with pytest.raises(TypeError, match="eigen must be a EigenpairOptions"):
        nrg.hks(V, F, 0.3, eigen=nrg.HeatKernelDiagonalOptions())
    with pytest.raises(nrg.InvalidInputError, match="tie tolerance"):
        nrg.geodesic_path(V, F, 0, 5, tie_tolerance=-1.0)


def test_write_mesh_refuses_what_would_not_read_back(tmp_path):
    bad = F.copy()
    bad[0, 0] = V.shape[0]
    with pytest.raises(nrg.InvalidInputError, match="outside"):
        nrg.write_mesh(str(tmp_path / "x.obj"), V, bad)
    nanV = V.copy()
    nanV[0, 0] = np.nan
    with pytest.raises(nrg.InvalidInputError, match="NaN"):
        nrg.write_mesh(str(tmp_path / "x.obj"), nanV, F)
    assert not (tmp_path / "x.obj").exists()
