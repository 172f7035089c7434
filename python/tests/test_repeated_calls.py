"""Repeated calls neither leak nor crash: 200 small detections in a loop."""
import json
import os

import numpy as np

import nrg


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_200_small_detections():
    V, F, bumps = nrg.bumpy_torus(bumps_around=6, bumps_across=4, samples_per_bump=4)
    first = None
    for i in range(200):
        s = nrg.detect(V, F, samples=bumps, max_iterations=1, threads=1)
        j = json.loads(s.to_json())
        j.pop("timings")
        j["lp"].pop("seconds")
        if first is None:
            first = j
        else:
            assert j == first, f"run {i} differs"
        if i == 20:
            warm = resident_bytes()  # after the allocators and caches have settled
        # Bad input on the way: the error path must not leak either.
        try:
            nrg.detect(V, F, samples=[bumps[0], bumps[0]])
        except nrg.InvalidInputError:
            pass
    assert first["patches"], "the small lattice gives a structure"
    grown = resident_bytes() - warm
    assert grown < 16 * 2**20, f"resident memory grew by {grown / 2**20:.1f} MiB over 180 detections"
