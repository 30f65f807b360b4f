# Moving meshes between Blender and the engine: the evaluated object (modifiers applied) in
# world space out, a new mesh data-block from the engine's result back.
import colorsys

import bpy
import numpy as np


def evaluated_world_mesh(context, obj, with_uvs=True):
    """(positions (n,3) float32 in world space, triangles (m,3) uint32, texcoords (n,2) float32
    or None) of obj with its modifiers applied; faces are triangulated. Blender keeps UVs per
    face corner; glTF per vertex, so a vertex whose corners differ in UV (a seam) goes out once
    per UV, as Blender's own glTF exporter writes it (the engine welds it back and keeps the
    seam). V is flipped to glTF's convention."""
    depsgraph = context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    me = evaluated.to_mesh()
    try:
        me.calc_loop_triangles()
        co = np.empty(len(me.vertices) * 3, dtype=np.float32)
        me.vertices.foreach_get("co", co)
        tris = np.empty(len(me.loop_triangles) * 3, dtype=np.int32)
        me.loop_triangles.foreach_get("vertices", tris)
        uv = None
        if with_uvs and me.uv_layers.active is not None and len(tris):
            corner_loops = np.empty(len(me.loop_triangles) * 3, dtype=np.int32)
            me.loop_triangles.foreach_get("loops", corner_loops)
            loop_uv = np.empty(len(me.loops) * 2, dtype=np.float32)
            me.uv_layers.active.data.foreach_get("uv", loop_uv)
            uv = loop_uv.reshape(-1, 2)[corner_loops]
    finally:
        evaluated.to_mesh_clear()
    m = np.array(obj.matrix_world, dtype=np.float64)
    world = (co.reshape(-1, 3).astype(np.float64) @ m[:3, :3].T + m[:3, 3]).astype(np.float32)
    if uv is None:
        return world, tris.reshape(-1, 3).astype(np.uint32), None
    # One glTF vertex per (Blender vertex, UV) pair.
    keys = np.column_stack([tris.astype(np.float64), uv.astype(np.float64)])
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    positions = world[unique[:, 0].astype(np.int64)]
    texcoords = np.column_stack([unique[:, 1], 1.0 - unique[:, 2]]).astype(np.float32)
    return positions, inverse.reshape(-1, 3).astype(np.uint32), texcoords


def _region_colours(ids):
    """A distinct colour per region id (golden-ratio hues)."""
    hues = (ids.astype(np.float64) * 0.6180339887498949) % 1.0
    rgb = np.array([colorsys.hsv_to_rgb(h, 0.65, 0.95) for h in hues], dtype=np.float32).reshape(-1, 3)
    return np.hstack([rgb, np.ones((len(rgb), 1), dtype=np.float32)])


def build_mesh(name, result, matrix_world):
    """A new mesh data-block from read_glb() output, in the local space of matrix_world."""
    m = np.array(matrix_world, dtype=np.float64)
    inverse = np.linalg.inv(m)
    pos = result["positions"].astype(np.float64) @ inverse[:3, :3].T + inverse[:3, 3]
    tris = result["triangles"]
    texcoords = result["vertex"].get("TEXCOORD_0")
    corner_uv = None
    if texcoords is not None and len(tris):
        # The engine splits vertices on UV seams (glTF has no corner attributes); Blender holds
        # UVs per corner, so vertices at one position become one again and each corner keeps
        # its own UV.
        corner_uv = texcoords[tris.ravel()].astype(np.float32)
        pos, first, welded = np.unique(pos, axis=0, return_index=True, return_inverse=True)
        tris = welded.reshape(-1)[tris].astype(np.uint32)
        result = dict(result, vertex={k: v[first] for k, v in result["vertex"].items() if k != "TEXCOORD_0"})
    me = bpy.data.meshes.new(name)
    me.vertices.add(len(pos))
    me.vertices.foreach_set("co", pos.astype(np.float32).ravel())
    if len(tris):
        me.loops.add(tris.size)
        me.loops.foreach_set("vertex_index", tris.astype(np.int32).ravel())
        me.polygons.add(len(tris))
        me.polygons.foreach_set("loop_start", np.arange(0, tris.size, 3, dtype=np.int32))
        me.polygons.foreach_set("loop_total", np.full(len(tris), 3, dtype=np.int32))
    me.update(calc_edges=True)
    if corner_uv is not None:
        layer = me.uv_layers.new(name="UVMap")
        layer.data.foreach_set("uv", np.column_stack([corner_uv[:, 0], 1.0 - corner_uv[:, 1]]).ravel())
    for attr_name, values in result["vertex"].items():
        if attr_name == "NORMAL":
            continue
        _set_attribute(me, attr_name, "POINT", values)
    for attr_name, values in result["face"].items():
        _set_attribute(me, attr_name, "FACE", values)
        if values.dtype.kind == "u" and values.shape[1] == 1 and len(tris):
            # Region ids also become a colour attribute, one colour per region, on the corners.
            colours = np.repeat(_region_colours(values[:, 0]), 3, axis=0)
            ca = me.color_attributes.new(attr_name.lstrip("_") + "_colour", "FLOAT_COLOR", "CORNER")
            ca.data.foreach_set("color", colours.ravel())
    normals = result["vertex"].get("NORMAL")
    if normals is not None and len(tris):
        # Custom split normals, in local space: n_local = M^T n_world, normalised.
        local = normals.astype(np.float64) @ m[:3, :3]
        local /= np.maximum(np.linalg.norm(local, axis=1, keepdims=True), 1e-30)
        me.polygons.foreach_set("use_smooth", np.ones(len(tris), dtype=bool))
        me.use_auto_smooth = True
        me.normals_split_custom_set_from_vertices(local.astype(np.float32).tolist())
    elif normals is not None:
        _set_attribute(me, "NORMAL", "POINT", normals)
    me.validate(clean_customdata=False)
    return me


def _set_attribute(me, name, domain, values):
    values = np.asarray(values)
    comps = values.shape[1] if values.ndim > 1 else 1
    if values.dtype.kind in "ui":
        if comps != 1:
            return
        a = me.attributes.new(name, "INT", domain)
        a.data.foreach_set("value", values.astype(np.int64).astype(np.int32).ravel())
        return
    kinds = {1: ("FLOAT", "value"), 2: ("FLOAT2", "vector"), 3: ("FLOAT_VECTOR", "vector"), 4: ("FLOAT_COLOR", "color")}
    kind, field = kinds[comps]
    if name in me.attributes:
        return
    a = me.attributes.new(name, kind, domain)
    a.data.foreach_set(field, values.astype(np.float32).ravel())
