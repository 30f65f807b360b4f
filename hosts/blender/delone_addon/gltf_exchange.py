# The glTF 2.0 (.glb) files exchanged with the engine: a minimal writer for the mesh that
# goes out, and a reader for what Delone writes (one mesh, one primitive, custom attributes
# and per-face attributes named in the primitive's extras).
import json
import struct

import numpy as np

_COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def write_glb(path, positions, triangles, texcoords=None):
    """positions: (n, 3) float32 in world space; triangles: (m, 3) uint32 (m may be 0);
    texcoords: (n, 2) float32 in glTF's convention, or None."""
    positions = np.ascontiguousarray(positions, dtype=np.float32).reshape(-1, 3)
    triangles = np.ascontiguousarray(triangles, dtype=np.uint32).reshape(-1, 3)
    pos_bytes, idx_bytes = positions.tobytes(), triangles.tobytes()
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos_bytes), "target": 34962}]
    accessors = [{"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
                  "min": positions.min(axis=0).tolist() if len(positions) else [0, 0, 0],
                  "max": positions.max(axis=0).tolist() if len(positions) else [0, 0, 0]}]
    primitive = {"attributes": {"POSITION": 0}, "mode": 4 if len(triangles) else 0}
    binary = pos_bytes
    if len(triangles):
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(idx_bytes), "target": 34963})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5125, "count": triangles.size,
                          "type": "SCALAR"})
        primitive["indices"] = len(accessors) - 1
        binary += idx_bytes
    if texcoords is not None:
        uv_bytes = np.ascontiguousarray(texcoords, dtype=np.float32).reshape(-1, 2).tobytes()
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(uv_bytes), "target": 34962})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5126, "count": len(positions),
                          "type": "VEC2"})
        primitive["attributes"]["TEXCOORD_0"] = len(accessors) - 1
        binary += uv_bytes
    doc = {"asset": {"version": "2.0", "generator": "Delone for Blender"}, "buffers": [{"byteLength": len(binary)}],
           "bufferViews": views, "accessors": accessors, "meshes": [{"primitives": [primitive]}],
           "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    total = 12 + 8 + len(js) + 8 + len(binary)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, total))
        f.write(struct.pack("<I4s", len(js), b"JSON") + js)
        f.write(struct.pack("<I4s", len(binary), b"BIN\0") + binary)


def _accessor(doc, binary, index):
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(_COMPONENT[acc["componentType"]])
    comps = _COUNT[acc["type"]]
    count = acc["count"]
    offset = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    stride = view.get("byteStride", 0) or dtype.itemsize * comps
    raw = np.frombuffer(binary, dtype=np.uint8, count=stride * (count - 1) + dtype.itemsize * comps if count else 0,
                        offset=offset)
    rows = np.lib.stride_tricks.as_strided(raw, shape=(count, dtype.itemsize * comps), strides=(stride, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(count, comps)


def read_glb(path):
    """Returns {"positions": (n,3) float32, "triangles": (m,3) uint32,
    "vertex": {name: array}, "face": {name: array}} for a .glb written by Delone."""
    with open(path, "rb") as f:
        data = f.read()
    magic, version, _ = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF" or version != 2:
        raise ValueError(f"{path} is not a binary glTF 2.0 file")
    json_len, _ = struct.unpack_from("<I4s", data, 12)
    doc = json.loads(data[20:20 + json_len])
    bin_off = 20 + json_len
    bin_len, _ = struct.unpack_from("<I4s", data, bin_off)
    binary = data[bin_off + 8:bin_off + 8 + bin_len]
    prim = doc["meshes"][0]["primitives"][0]
    out = {"positions": _accessor(doc, binary, prim["attributes"]["POSITION"]).astype(np.float32),
           "triangles": np.zeros((0, 3), dtype=np.uint32), "vertex": {}, "face": {}}
    if "indices" in prim:
        out["triangles"] = _accessor(doc, binary, prim["indices"]).astype(np.uint32).reshape(-1, 3)
    extras = prim.get("extras", {})
    uint_names = set(extras.get("delone_uint_attributes", []))
    for name, index in prim["attributes"].items():
        if name == "POSITION":
            continue
        values = _accessor(doc, binary, index)
        out["vertex"][name] = values.astype(np.uint32) if name in uint_names else values.astype(np.float32)
    for name, index in extras.get("delone_face_attributes", {}).items():
        out["face"][name] = _accessor(doc, binary, index)
    return out
