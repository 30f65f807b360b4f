#!/usr/bin/python3
"""Open3D as the peer for normal estimation: estimate_normals (k nearest) and
orient_normals_consistent_tangent_plane(k) on an XYZ file with reference normals.

Usage: /usr/bin/python3 bench/normals_peer_open3d.py POINTS.xyz K
"""
import json
import sys
import time

import numpy as np
import open3d as o3d

path, k = sys.argv[1], int(sys.argv[2])
pcd = o3d.io.read_point_cloud(path, format="xyzn")
ref = np.asarray(pcd.normals).copy()
pcd.normals = o3d.utility.Vector3dVector(np.zeros_like(ref))
t0 = time.perf_counter()
pcd.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=k))
estimate = time.perf_counter() - t0
t0 = time.perf_counter()
pcd.orient_normals_consistent_tangent_plane(k)
orient = time.perf_counter() - t0
est = np.asarray(pcd.normals)
keep = np.linalg.norm(ref, axis=1) > 0
c = np.sum(est[keep] * ref[keep], axis=1) / (np.linalg.norm(est[keep], axis=1) * np.linalg.norm(ref[keep], axis=1))
ang = np.degrees(np.arccos(np.clip(np.abs(c), 0, 1)))
print(json.dumps({"peer": "Open3D " + o3d.__version__, "points": len(est), "k": k, "estimate_s": round(estimate, 3),
                  "orient_s": round(orient, 3), "mean_error_degrees": round(float(ang.mean()), 2),
                  "p90_error_degrees": round(float(np.percentile(ang, 90)), 2),
                  "oriented_like_reference": round(float(np.mean(c > 0)), 4)}))
