#!/usr/bin/env python3
"""Writes the bad-input corpus: files that are broken the ways real files break (truncated at
many lengths, wrong magic, lying lengths and counts, out-of-range indices, NaN and Inf,
degenerate and zero-area triangles, non-manifold edges, empty, absurd counts in headers).
Deterministic; the committed files are its output (python3 make_corpus.py rewrites them)."""
import json
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))
files = {}


def put(name, data):
    files[name] = data if isinstance(data, bytes) else data.encode()


# A small valid glb: a tetrahedron, positions float32 and indices uint16.
P = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
T = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def glb(positions=P, tris=T, count=None, index_count=None, version=2, magic=b"glTF", json_extra=None,
        bin_len_delta=0, total_delta=0, json_len_delta=0, drop_bin=False, component=5123):
    pos = b"".join(struct.pack("<3f", *p) for p in positions)
    idx = b"".join(struct.pack("<3H", *t) for t in tris)
    idx += b"\0" * ((4 - len(idx) % 4) % 4)
    binary = pos + idx
    finite = [p for p in positions if all(abs(c) < 1e30 for c in p)]  # JSON has no NaN or Inf
    lo = [min(p[i] for p in finite) for i in range(3)]
    hi = [max(p[i] for p in finite) for i in range(3)]
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(binary) - len(pos)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": count or len(positions), "type": "VEC3",
                       "min": lo, "max": hi},
                      {"bufferView": 1, "componentType": component, "count": index_count or 3 * len(tris),
                       "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0,
    }
    if json_extra:
        json_extra(doc)
    j = json.dumps(doc).encode()
    j += b" " * ((4 - len(j) % 4) % 4)
    chunks = struct.pack("<I4s", len(j) + json_len_delta, b"JSON") + j
    if not drop_bin:
        chunks += struct.pack("<I4s", len(binary) + bin_len_delta, b"BIN\0") + binary
    return magic + struct.pack("<II", version, 12 + len(chunks) + total_delta) + chunks


good = glb()
put("empty.glb", b"")
for n in (4, 10, 12, 20, len(good) // 3, len(good) // 2, len(good) - 1):
    put(f"glb_truncated_at_{n}.glb", good[:n])
put("glb_wrong_magic.glb", glb(magic=b"glTX"))
put("glb_version_1.glb", glb(version=1))
put("glb_total_length_lies_long.glb", glb(total_delta=4096))
put("glb_total_length_lies_short.glb", glb(total_delta=-40))
put("glb_json_length_lies.glb", glb(json_len_delta=100000))
put("glb_bin_chunk_missing.glb", glb(drop_bin=True))
put("glb_accessor_count_lies.glb", glb(count=4000000))
put("glb_absurd_accessor_count.glb", glb(count=4294967295))
def zero_positions(doc):  # no buffer view: 4M positions "all zeros" in a 600-byte file (fuzz_glb)
    del doc["accessors"][0]["bufferView"]
    doc["accessors"][0]["count"] = 4000000


put("glb_zero_accessor_of_4m_positions.glb", glb(json_extra=zero_positions))
put("glb_index_out_of_range.glb", glb(tris=[(0, 1, 2), (0, 1, 9)] + T[2:]))
put("glb_nan_position.glb", glb(positions=[(0, 0, 0), (1, 0, 0), (0, float("nan"), 0), (0, 0, 1)]))
put("glb_inf_position.glb", glb(positions=[(0, 0, 0), (float("inf"), 0, 0), (0, 1, 0), (0, 0, 1)]))
put("glb_bad_component_type.glb", glb(component=9999))


def view_beyond(doc):
    doc["bufferViews"][0]["byteOffset"] = 1 << 30


put("glb_buffer_view_beyond_buffer.glb", glb(json_extra=view_beyond))
put("gltf_invalid_json.gltf", '{"asset": {"version": "2.0"}, "meshes": [{"primitives": [}]}')
put("gltf_truncated_json.gltf", json.dumps({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 12}]})[:40])
put("gltf_missing_bin.gltf", json.dumps({
    "asset": {"version": "2.0"}, "buffers": [{"uri": "does_not_exist.bin", "byteLength": 48}],
    "bufferViews": [{"buffer": 0, "byteLength": 48}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]}))
put("gltf_corrupt_data_uri.gltf", json.dumps({
    "asset": {"version": "2.0"},
    "buffers": [{"uri": "data:application/octet-stream;base64,@@@not base64@@@", "byteLength": 48}],
    "bufferViews": [{"buffer": 0, "byteLength": 48}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]}))
put("gltf_number_overflow.gltf", '{"asset": {"version": "2.0"}, "accessors": [{"count": 4, "max": [1e99999]}]}')  # fuzz_gltf
put("gltf_no_meshes.gltf", json.dumps({"asset": {"version": "2.0"}}))

# OBJ
put("empty.obj", "")
put("obj_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
put("obj_negative_index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n")
put("obj_index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
put("obj_nan_vertex.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj_inf_by_overflow.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj_too_few_coordinates.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj_garbage_coordinates.obj", "v a b c\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj_truncated_mid_line.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2")
put("obj_binary_garbage.obj", bytes(range(256)) * 4)

# OFF
put("empty.off", "")
put("off_wrong_magic.off", "OFX\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("off_absurd_counts.off", "OFF\n1000000000000 2000000000000 0\n0 0 0\n")
put("off_counts_exceed_content.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("off_negative_count.off", "OFF\n-3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("off_face_of_two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")
put("off_face_claims_a_million_vertices.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000 0 1 2\n")
put("off_index_out_of_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n")
put("off_nan.off", "OFF\n3 1 0\n0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n")
put("off_header_only.off", "OFF\n")

# PLY
ply_head = ("ply\nformat {fmt} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
            "element face {nf}\nproperty list uchar int vertex_indices\nend_header\n")
put("empty.ply", "")
put("ply_magic_only.ply", "ply\n")
put("ply_unknown_format.ply", ply_head.format(fmt="binary_middle_endian", nv=3, nf=1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("ply_absurd_vertex_count.ply", ply_head.format(fmt="ascii", nv=10**15, nf=1) + "0 0 0\n")
put("ply_index_out_of_range.ply", ply_head.format(fmt="ascii", nv=3, nf=1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n")
put("ply_ascii_index_beyond_int.ply", ply_head.format(fmt="ascii", nv=3, nf=1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 " + "4" * 72 + "\n")  # found by fuzz_ply
verts = b"".join(struct.pack("<3f", *p) for p in P)
faces = b"".join(struct.pack("<B3i", 3, *t) for t in T)
binply = ply_head.format(fmt="binary_little_endian", nv=4, nf=4).encode() + verts + faces
for n in (len(binply) - 1, len(binply) - 20, len(binply) - len(faces) - 5):
    put(f"ply_binary_truncated_{n}.ply", binply[:n])
put("ply_binary_list_count_lies.ply", ply_head.format(fmt="binary_little_endian", nv=4, nf=1).encode() + verts
    + struct.pack("<B3i", 255, 0, 1, 2))
put("ply_binary_nan.ply", ply_head.format(fmt="binary_little_endian", nv=4, nf=4).encode()
    + struct.pack("<3f", float("nan"), 0, 0) + verts[12:] + faces)

# STL
def stl_binary(tris, count=None):
    body = b"".join(struct.pack("<12fH", 0, 0, 0, *a, *b, *c, 0) for a, b, c in tris)
    return b"\0" * 80 + struct.pack("<I", len(tris) if count is None else count) + body


tet = [(P[a], P[b], P[c]) for a, b, c in T]
put("empty.stl", "")
put("stl_83_bytes.stl", stl_binary(tet)[:83])
put("stl_count_lies.stl", stl_binary(tet, count=1000))
put("stl_absurd_count.stl", stl_binary(tet, count=0xFFFFFFFF))
put("stl_zero_triangles.stl", stl_binary([]))
put("stl_nan.stl", stl_binary([((0, 0, 0), (1, float("nan"), 0), (0, 1, 0))] + tet[1:]))
put("stl_ascii_truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0")
put("stl_ascii_bad_number.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex one 0 0\n"
    "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n")

# XYZ
put("empty.xyz", "")
put("xyz_nan.xyz", "0 0 0\n1 nan 0\n")
put("xyz_garbage.xyz", "0 0 0\nhello world again\n")
put("xyz_two_columns.xyz", "0 0\n1 1\n")

# Valid but messy or degenerate: these must be handled (repaired, or refused with the reason).
put("degenerate_all_zero_area.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n3 0 2 1\n")
put("degenerate_single_triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("degenerate_repeated_vertex_faces.off", "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
    "3 0 3 2\n3 1 2 3\n3 1 1 2\n")
put("nonmanifold_edge_three_triangles.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
    "3 0 1 2\n3 1 0 3\n3 0 1 4\n")
put("degenerate_identical_points.xyz", "1 1 1\n" * 50)
put("degenerate_huge_coordinates.off", "OFF\n4 4 0\n0 0 0\n1e300 0 0\n0 1e300 0\n0 0 1e300\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
put("degenerate_tiny_coordinates.off", "OFF\n4 4 0\n0 0 0\n1e-300 0 0\n0 1e-300 0\n0 0 1e-300\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")

if __name__ == "__main__":
    for name in os.listdir(here):
        if name not in ("make_corpus.py", "README.md", "expected.tsv") and not name.startswith("."):
            os.remove(os.path.join(here, name))
    for name, data in sorted(files.items()):
        with open(os.path.join(here, name), "wb") as f:
            f.write(data)
    print(len(files), "files")
