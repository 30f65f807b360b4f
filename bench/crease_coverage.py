#!/usr/bin/env python3
"""How much of a mesh's creases an output's edges cover (issue 18): the input's creases are its
edges whose faces' normals differ by more than ANGLE degrees; an output edge lies on them when
both its ends are within 1e-7 of the diagonal of a crease segment; a point of a crease is
covered when such an edge passes within DISTANCE (relative to the diagonal) of it. Prints JSON:
the crease length, the uncovered length (absolute and relative to the diagonal).
Usage: crease_coverage.py INPUT.off OUTPUT.off [ANGLE=60] [DISTANCE=0.001]"""
import collections, json, math, sys


def read_off(path):
    words = [w for line in open(path) for w in line.split('#')[0].split()]
    assert words[0] == 'OFF', path
    nv, nf = int(words[1]), int(words[2])
    at = 4
    v = [tuple(map(float, words[at + 3 * i: at + 3 * i + 3])) for i in range(nv)]
    at += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(words[at])
        ids = list(map(int, words[at + 1: at + 1 + k]))
        at += 1 + k
        faces += [(ids[0], ids[j], ids[j + 1]) for j in range(1, k - 1)]
    return v, faces


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def seg_dist(x, a, b):
    d, w = sub(b, a), sub(x, a)
    dd = dot(d, d)
    t = max(0.0, min(1.0, dot(w, d) / dd)) if dd > 0 else 0.0
    return math.dist(x, (a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]))


class Grid:
    def __init__(self, h): self.h, self.cells = h, collections.defaultdict(list)
    def key(self, p): return tuple(int(math.floor(c / self.h)) for c in p)
    def add_segment(self, a, b, item):
        n = max(1, int(math.dist(a, b) / self.h) + 1)
        keys = {self.key([a[k] + (b[k] - a[k]) * i / n for k in range(3)]) for i in range(n + 1)}
        for key in keys:
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        self.cells[(key[0] + dx, key[1] + dy, key[2] + dz)].append(item)
    def near(self, p): return self.cells.get(self.key(p), [])


def main():
    vin, fin = read_off(sys.argv[1])
    vout, fout = read_off(sys.argv[2])
    angle = float(sys.argv[3]) if len(sys.argv) > 3 else 60
    rel = float(sys.argv[4]) if len(sys.argv) > 4 else 0.001
    lo = [min(p[k] for p in vin) for k in range(3)]
    hi = [max(p[k] for p in vin) for k in range(3)]
    diag = math.dist(lo, hi)
    normal = []
    for f in fin:
        n = cross(sub(vin[f[1]], vin[f[0]]), sub(vin[f[2]], vin[f[0]]))
        ln = math.sqrt(dot(n, n)) or 1
        normal.append((n[0] / ln, n[1] / ln, n[2] / ln))
    faces = collections.defaultdict(list)
    for i, f in enumerate(fin):
        for k in range(3):
            faces[tuple(sorted((f[k], f[(k + 1) % 3])))].append(i)
    limit = math.cos(math.radians(angle))
    creases = [(vin[a], vin[b]) for (a, b), fs in faces.items()
               if len(fs) == 2 and dot(normal[fs[0]], normal[fs[1]]) < limit]
    grid = Grid(0.01 * diag)
    for i, (a, b) in enumerate(creases):
        grid.add_segment(a, b, i)
    tol = 1e-7 * diag
    on = [any(seg_dist(p, *creases[i]) <= tol for i in grid.near(p)) for p in vout]
    chords = set()
    for f in fout:
        for k in range(3):
            a, b = f[k], f[(k + 1) % 3]
            if on[a] and on[b]:
                chords.add((min(a, b), max(a, b)))
    cgrid = Grid(max(0.01 * diag, 2 * rel * diag))
    chord_list = [(vout[a], vout[b]) for a, b in chords]
    for i, (a, b) in enumerate(chord_list):
        cgrid.add_segment(a, b, i)
    length = uncovered = 0.0
    for a, b in creases:
        l = math.dist(a, b)
        length += l
        for k in range(20):
            t = (k + 0.5) / 20
            x = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]))
            if not any(seg_dist(x, *chord_list[i]) <= rel * diag for i in cgrid.near(x)):
                uncovered += l / 20
    print(json.dumps({"crease_length": length, "uncovered": uncovered, "uncovered_relative": uncovered / diag,
                      "output_edges_on_creases": len(chords)}))


main()
