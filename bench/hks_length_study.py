"""The HKS sampling time on the synthetic benchmark (issue #3): for each diffusion length
sqrt(4t) = L * d_s, do the HKS samples hit every element of a synthetic pattern (true and extra)
once, and nothing else?

Surfaces: genus 0-3, tri and quad lattices, 0% and 100% extra elements, delta 0 and 0.1 spacings,
seeds 1 and 2 (64 surfaces). A sample hits the element it is nearest to within 0.25 spacings
(Euclidean); a sample near none is a stray.

    PYTHONPATH=build/release/python python3 bench/hks_length_study.py [L1,L2,...] [method]

method is an HksSampleOptions method (contour, eigen, lanczos, probing); the defaults are the
lengths 0.3,0.4,0.5,0.7,1.0 and contour. About 4 minutes per length on 2 cores.
"""
import collections
import itertools
import sys
import time

import numpy as np

import nrg

lengths = [float(x) for x in sys.argv[1].split(",")] if len(sys.argv) > 1 else [0.3, 0.4, 0.5, 0.7, 1.0]
method = sys.argv[2] if len(sys.argv) > 2 else "contour"
rows = []  # genus, extra, length, elements, recall, strays, duplicates, d_s / spacing
t0 = time.time()
for genus, pattern, extra, delta, seed in itertools.product([0, 1, 2, 3], ["tri", "quad"], [0.0, 1.0], [0.0, 0.1],
                                                            [1, 2]):
    p = nrg.synthetic_pattern(genus=genus, pattern=pattern, extra=extra, delta=delta, seed=seed)
    V, F = p["V"], p["F"]
    elements = V[np.array(p["samples"])]
    spacing = p["spacing"]
    for length in lengths:
        r = nrg.samples(V, F, hks_length=length, method=method)
        d = np.linalg.norm(V[r["samples"]][:, None, :] - elements[None, :, :], axis=2)
        near = d.min(1) < 0.25 * spacing
        hits = np.bincount(d[near].argmin(1), minlength=len(elements))
        rows.append((genus, extra, length, len(elements), (hits >= 1).mean(), (~near).sum(), (hits > 1).sum(),
                     r["spacing"] / spacing))
print("HKS method %s, %.0f s" % (method, time.time() - t0))
print("length extra  recall  strays/element  duplicates/element  d_s/spacing  min recall")
groups = collections.defaultdict(list)
for row in rows:
    groups[(row[2], row[1])].append(row)
for (length, extra), rs in sorted(groups.items()):
    a = np.array([[r[4], r[5] / r[3], r[6] / r[3], r[7]] for r in rs])
    print("%5.2f  %4.1f   %.3f   %.3f           %.3f               %.2f         %.3f" % (length, extra, *a.mean(0),
                                                                                       a[:, 0].min()))
print("per genus: recall / strays per element, without | with extra elements")
for length in lengths:
    line = "%5.2f" % length
    for genus in range(4):
        cells = []
        for extra in (0.0, 1.0):
            rs = [r for r in rows if r[2] == length and r[0] == genus and r[1] == extra]
            cells.append("%.3f/%.3f" % (np.mean([r[4] for r in rs]), np.mean([r[5] / r[3] for r in rs])))
        line += "  g%d %s | %s" % (genus, cells[0], cells[1])
    print(line)
