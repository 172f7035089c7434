"""Repeated calls neither leak nor crash: 200 small detections in a loop, with other calls."""
import gc
import json
import os
import weakref

import numpy as np

import nrg


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_200_small_detections():
    V, F, bumps = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    first = None
    rss = {}
    refs = []
    for i in range(200):
        s = nrg.detect(V, F, samples=bumps, max_iterations=1, threads=1)
        refs.append(weakref.ref(s))
        j = json.loads(s.to_json())
        j.pop("timings")
        j["lp"].pop("seconds")
        j["lp"].pop("relaxation_seconds", None)
        for q in j["lp"].get("programs", []):
            q.pop("seconds")
        if first is None:
            first = j
        else:
            assert j == first, f"run {i} differs"
        # Other calls, and the error path, on the way.
        d = nrg.geodesic_distance(V, F, int(bumps[i % len(bumps)]), max_distance=0.3)
        assert np.isfinite(d).sum() > 1
        p = nrg.geodesic_path(V, F, int(bumps[0]), int(bumps[1]))
        assert p["length"] > 0
        try:
            nrg.detect(V, F, samples=[bumps[0], bumps[0]])
        except nrg.InvalidInputError:
            pass
        del s
        if i in (49, 124, 199):
            gc.collect()
            rss[i] = resident_bytes()
    assert first["patches"], "the small lattice gives a structure"
    assert all(r() is None for r in refs), "a Structure outlived its last reference"
    # After the first 50 runs (allocator pools, caches), the next two stretches of 75 runs must
    # not keep growing: a leak of one small Structure per run (~40 KB) would add ~3 MB each.
    second, third = rss[124] - rss[49], rss[199] - rss[124]
    assert third < 2 * 2**20, f"resident memory grew by {third / 2**20:.2f} MiB over runs 125-199 ({second / 2**20:.2f} before)"
