#!/usr/bin/env python3
# An ellipsoid (2, 1, 0.5) as an icosphere of the given level scaled: a smooth surface whose
# curvature varies by a factor of 32, for convergence runs far below the mesh's own resolution.
# Usage: python3 bench/make_ellipsoid.py LEVEL OUT.off
import math, sys

level, out = int(sys.argv[1]), sys.argv[2]
t = (1 + 5 ** 0.5) / 2
V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
     (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
V = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in V]
F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
     (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
     (8, 6, 7), (9, 8, 1)]
for _ in range(level):
    cache, nf = {}, []
    def mid(a, b):
        k = (min(a, b), max(a, b))
        if k not in cache:
            p = [(V[a][i] + V[b][i]) / 2 for i in range(3)]
            n = math.sqrt(sum(x * x for x in p))
            V.append(tuple(x / n for x in p))
            cache[k] = len(V) - 1
        return cache[k]
    for a, b, c in F:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    F = nf
with open(out, "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(V), len(F)))
    for x, y, z in V:
        f.write("%.17g %.17g %.17g\n" % (2 * x, y, 0.5 * z))
    for a, b, c in F:
        f.write("3 %d %d %d\n" % (a, b, c))
