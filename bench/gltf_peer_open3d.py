#!/usr/bin/python3
"""Open3D as the peer for glTF I/O: reads and writes the same files Delone's benchmark wrote.

Usage: /usr/bin/python3 bench/gltf_peer_open3d.py OUT_DIR   (after delone_bench_gltf OUT_DIR)
"""
import sys
import time

import open3d as o3d

out = sys.argv[1]
print("| step | seconds | M triangles/s |\n|---|---|---|")
for ext in ("glb", "gltf"):
    path = f"{out}/bench.{ext}"
    t0 = time.perf_counter()
    mesh = o3d.io.read_triangle_mesh(path)
    read = time.perf_counter() - t0
    tris = len(mesh.triangles) / 1e6
    t0 = time.perf_counter()
    ok = o3d.io.write_triangle_mesh(f"{out}/open3d.{ext}", mesh)
    write = time.perf_counter() - t0
    if not ok or tris == 0:
        sys.exit(f"Open3D failed on {path}")
    print(f"| write .{ext} | {write:.3f} | {tris / write:.2f} |")
    print(f"| read .{ext} | {read:.3f} | {tris / read:.2f} |")
