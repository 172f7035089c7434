"""detect() gives what `nrg detect` gives, releases the GIL, and runs in several threads at once."""
import copy
import json
import threading
import time

import numpy as np
import pytest

import nrg

KEYS = ["mesh", "pattern", "location_points", "curves", "patches", "samples", "lp", "iterations", "converged",
        "regularity", "smoothing", "candidates", "timings", "parameters"]


def comparable(j):
    """structure.json without what differs between two runs: wall times, and the input's name."""
    j = json.loads(json.dumps(j))
    j.pop("timings")
    j["lp"].pop("seconds")
    j["lp"].pop("relaxation_seconds", None)
    for q in j["lp"].get("programs", []):
        q.pop("seconds")
    j["parameters"].pop("mesh")
    j["parameters"].pop("samples_file")
    return j


@pytest.fixture(scope="module")
def small():
    V, F, bumps = nrg.bumpy_torus(bumps_around=8, bumps_across=4, samples_per_bump=5)
    return V, F, bumps


def test_demo_is_identical_to_the_cli(tmp_path, cli):
    cli("detect", "--out", tmp_path)  # no MESH: the built-in demo surface
    expected = json.loads((tmp_path / "structure.json").read_text())
    V, F, _ = nrg.bumpy_torus()
    s = nrg.detect(V, F)
    got = json.loads(s.to_json())
    assert got["pattern"] == "quad" and len(got["patches"]) == 72
    assert comparable(got) == comparable(expected)
    assert expected["parameters"]["mesh"] == "built-in demo" and got["parameters"]["mesh"] == "(V, F) arrays"
    assert set(KEYS) == set(got)  # every key of structure.json is an attribute
    for key in KEYS:
        assert getattr(s, key) == got[key], key
    assert json.loads(s.to_json(indent=None)) == got and "\n" not in s.to_json(indent=None)


def test_given_samples_and_options_are_identical_to_the_cli(tmp_path, cli, small):
    V, F, bumps = small
    mesh = tmp_path / "t.obj"
    nrg.write_mesh(str(mesh), V, F)
    samples = tmp_path / "s.txt"
    samples.write_text("# the bump tops\n" + "\n".join(map(str, bumps)) + "\n")
    cli("detect", mesh, "--samples", samples, "--pattern", "tri", "--mode", "complete", "--max-iterations", 2,
        "--out", tmp_path / "cli")
    expected = json.loads((tmp_path / "cli" / "structure.json").read_text())
    s = nrg.detect(V, F, samples=bumps, pattern="tri", mode="complete", max_iterations=2)
    assert comparable(json.loads(s.to_json())) == comparable(expected)
    # Structure.write() writes the files `nrg detect --out` writes.
    s.write(str(tmp_path / "py"))
    written = json.loads((tmp_path / "py" / "structure.json").read_text())
    assert comparable(written) == comparable(expected)
    for name in ("structure.ply", "curves.ply", "samples.ply"):
        assert (tmp_path / "py" / name).stat().st_size > 0
    assert (tmp_path / "py" / "structure.json").read_text() == s.to_json() + "\n"


def test_options_object_and_keywords(small):
    V, F, bumps = small
    o = nrg.DetectOptions(pattern="quad", max_iterations=1)
    o.patch.max_per_curve_side = 2  # nested options are live attributes
    a = nrg.detect(V, F, samples=bumps, options=o)
    b = nrg.detect(V, F, samples=bumps, pattern="quad", max_iterations=1, patch={"max_per_curve_side": 2})
    assert comparable(json.loads(a.to_json())) == comparable(json.loads(b.to_json()))
    assert a.parameters["max_per_curve_side"] == 2 and a.pattern == "quad"
    assert nrg.DetectOptions().patch.max_per_curve_side == 4  # the C++ default
    assert nrg.DetectOptions(pattern="quad") == nrg.DetectOptions(pattern="quad") != nrg.DetectOptions()
    c = copy.deepcopy(o)
    c.patch.max_per_curve_side = 3
    assert o.patch.max_per_curve_side == 2 and c != o
    with pytest.raises(TypeError, match="option 'max_iterations' of DetectOptions"):
        nrg.DetectOptions(max_iterations="three")
    with pytest.raises(TypeError, match="options must be a DetectOptions"):
        nrg.detect(V, F, samples=bumps, options=nrg.HksSampleOptions())
    with pytest.raises(TypeError, match="patch must be a CandidatePatchOptions or a dict"):
        nrg.DetectOptions(patch=nrg.SelectionSolveOptions())
    with pytest.raises(TypeError, match="patch must be a CandidatePatchOptions or a dict"):
        o.patch = nrg.SelectionSolveOptions()
    assert "max_corner_deviation" in nrg.CandidatePatchOptions.fields
    assert nrg.CandidatePatchOptions().corner_scale == 0
    with pytest.raises(nrg.InvalidInputError, match="corner scale"):
        nrg.detect(V, F, samples=bumps, patch={"corner_scale": 2.0})
    assert nrg.DetectOptions().smoothing == -1  # auto
    with pytest.raises(nrg.InvalidInputError, match="smoothing"):
        nrg.detect(V, F, samples=bumps, smoothing=-2)


def test_empty_structure_is_a_result(small):
    V, F, bumps = small
    s = nrg.detect(V, F, samples=bumps[:3], max_iterations=1, max_distance=1e-3)
    assert s.pattern == "none" and s.patches == [] and s.location_points == []


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # hks from 10 eigenpairs is truncated: not the point
@pytest.mark.parametrize("work", ["detect", "geodesic", "hks", "samples"])
def test_the_gil_is_released(work):
    # A mesh where building and validating the arrays alone takes a while.
    V, F, bumps = nrg.bumpy_torus(bumps_around=24, bumps_across=12, samples_per_bump=6)
    calls = {
        # quad alone: a few seconds of C++ work (auto also solves the tri program, minutes here)
        "detect": lambda: nrg.detect(V, F, samples=bumps, pattern="quad", max_iterations=1),
        # Each about a second of work: a call of 0.1 s is too short to count ticks reliably.
        "geodesic": lambda: [nrg.geodesic_distance(V, F, s, max_distance=0.05) for s in range(60)],
        "hks": lambda: [nrg.hks(V, F, 0.5, eigenpairs=10) for _ in range(8)],
        "samples": lambda: [nrg.samples(V, F, refinements=0, eigenpairs=20) for _ in range(4)],
    }
    def ticks_while(busy):
        """Wake-ups of 1 ms sleeps that this (main) thread gets while busy() is true."""
        ticks = 0
        while busy():
            ticks += 1
            time.sleep(0.001)
        return ticks

    start = time.perf_counter()
    idle_rate = ticks_while(lambda: time.perf_counter() - start < 0.2) / (time.perf_counter() - start)
    done = threading.Event()
    t = threading.Thread(target=lambda: (calls[work](), done.set()))
    start = time.perf_counter()
    t.start()
    ticks = ticks_while(lambda: not done.is_set())
    elapsed = time.perf_counter() - start
    t.join()
    # Holding the GIL through the C++ work would starve this thread for all of `elapsed` (a
    # handful of ticks at most). A released GIL still shares the cores with the work and, under
    # ctest -j, with another test: 0.3-0.8 of the idle rate has been seen, hence the 0.2.
    assert ticks >= 0.2 * idle_rate * elapsed, (ticks, idle_rate, elapsed)


def test_detections_in_threads_agree(small):
    V, F, bumps = small
    sequential = [comparable(json.loads(nrg.detect(V, F, samples=bumps, pattern=p, threads=1).to_json()))
                  for p in ("tri", "quad")]
    results = [None, None]

    def run(i, p):
        results[i] = comparable(json.loads(nrg.detect(V, F, samples=bumps, pattern=p, threads=1).to_json()))

    threads = [threading.Thread(target=run, args=(i, p)) for i, p in enumerate(("tri", "quad"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential
