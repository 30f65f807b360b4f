# Runs inside a real Blender (background mode): installs the add-on from its zip, then runs
# every operator on a UV sphere, Suzanne and an imported armadillo, checking results,
# reports, normals and attributes, undo, cancellation, a bad parameter and a missing engine.
# Usage: blender -b --factory-startup --python-exit-code 1 --python test_addon.py -- ZIP ARMADILLO.ply TEST_PLUGINS
import json
import math
import sys
import time
import traceback

import addon_utils
import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
ZIP, ARMADILLO, TEST_PLUGINS, REMESHED_TEXTURED_GLB = argv[0], argv[1], argv[2], argv[3]
passed, failed = 0, 0


def check(name, condition, detail=""):
    global passed, failed
    if condition:
        passed += 1
        print(f"ok - {name}")
    else:
        failed += 1
        print(f"FAIL - {name} {detail}")


def expect_error(name, call, fragment):
    try:
        call()
    except RuntimeError as e:
        check(name, fragment in str(e), f"message was: {e}")
        return
    check(name, False, "no error raised")


def select_only(*objects):
    bpy.ops.object.select_all(action="DESELECT")
    for o in objects:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def report_of(obj):
    return json.loads(obj["delone_report"])


def main():
    bpy.ops.preferences.addon_install(filepath=ZIP)
    addon_utils.enable("delone_addon", default_set=True)
    check("add-on registered", hasattr(bpy.types, "MESH_OT_delone_normals_estimate") and
          hasattr(bpy.types, "MESH_OT_delone_measure_quality") and hasattr(bpy.types, "VIEW3D_PT_delone"))
    prefs = bpy.context.preferences.addons["delone_addon"].preferences
    from delone_addon import engine, operators

    check("bundled engine found", engine.find_cli(prefs).endswith("delone_addon/bin/delone"), engine.find_cli(prefs))
    # Properties come from the schemas: limits, enums, defaults, tooltips.
    props = bpy.ops.mesh.delone_normals_estimate.get_rna_type().properties
    check("integer property with schema limits", props["k"].hard_min == 3 and props["k"].hard_max == 512 and
          props["k"].default == 17)
    check("enum property from the schema", {i.identifier for i in props["method"].enum_items} ==
          {"auto", "pca", "jet", "poles", "robust", "vcm", "faces", "adaptive"})
    check("tooltip from the schema description", "nearest neighbours" in props["k"].description)
    check("vector property from an array schema", props["viewpoint"].array_length == 3)

    # UV sphere: face normals come back as custom split normals, outward.
    bpy.ops.mesh.primitive_uv_sphere_add(radius=2.0, location=(1, 2, 3))
    sphere = bpy.context.active_object
    original = sphere.data.name
    nverts = len(sphere.data.vertices)
    bpy.ops.ed.undo_push(message="before delone")
    result = bpy.ops.mesh.delone_normals_estimate(method="faces")
    check("normals on the sphere finished", result == {"FINISHED"}, str(result))
    me = sphere.data
    check("sphere data replaced by a new data-block", me.name != original)
    check("sphere vertex count kept", len(me.vertices) == nverts, f"{len(me.vertices)} vs {nverts}")
    check("custom split normals set", me.has_custom_normals)
    me.calc_normals_split()
    worst = 0.0
    for loop in me.loops:
        co = me.vertices[loop.vertex_index].co
        n = loop.normal
        c = (co.x * n.x + co.y * n.y + co.z * n.z) / max(co.length, 1e-12)
        worst = max(worst, math.degrees(math.acos(max(-1.0, min(1.0, c)))))
    check("normals radial and outward (local space, object moved)", worst < 10.0, f"worst {worst:.2f} degrees")
    rep = report_of(sphere)
    check("report stored on the object", rep["status"] == "ok" and rep["normals"]["orientation"] == "outward")
    check("summary for the panel", "vertices" in sphere["delone_summary"])

    # Undo restores the input mesh. In background mode operators do not push undo steps
    # themselves, so push the step a windowed session pushes after an UNDO operator; undo
    # needs the (hidden) window in the context.
    bpy.ops.ed.undo_push(message="delone normals")
    sphere_name = sphere.name
    window = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=window, screen=window.screen, area=window.screen.areas[0]):
        bpy.ops.ed.undo()
    sphere = bpy.data.objects[sphere_name]
    check("undo restores the input", sphere.data.name == original, sphere.data.name)

    # Suzanne: measure.quality gives a report and leaves the mesh alone.
    bpy.ops.mesh.primitive_monkey_add()
    suzanne = bpy.context.active_object
    data_before = suzanne.data.name
    check("quality on Suzanne", bpy.ops.mesh.delone_measure_quality() == {"FINISHED"})
    rep = report_of(suzanne)
    check("quality report numbers", rep["quality"]["triangles"] == 968 and rep["topology"]["components"] >= 1,
          json.dumps(rep.get("quality", {}))[:200])
    check("report-only operation keeps the mesh", suzanne.data.name == data_before)

    # Hausdorff between Suzanne and a moved copy: the second selected object is input B.
    bpy.ops.object.duplicate()
    copy = bpy.context.active_object
    copy.location.x += 0.25
    select_only(suzanne, copy)
    check("hausdorff with two objects", bpy.ops.mesh.delone_measure_hausdorff(samples=20000) == {"FINISHED"})
    h = report_of(suzanne)["hausdorff"]
    check("hausdorff of a copy moved by 0.25 is at most 0.25", 0.05 < h["max"] <= 0.25 + 1e-4, str(h["max"]))

    # An imported armadillo: jet normals on its vertices, oriented outward.
    bpy.ops.import_mesh.ply(filepath=ARMADILLO)
    arm = bpy.context.active_object
    check("armadillo imported", len(arm.data.vertices) == 26002, str(len(arm.data.vertices)))
    check("jet normals on armadillo", bpy.ops.mesh.delone_normals_estimate(method="jet", k=24) == {"FINISHED"})
    rep = report_of(arm)
    check("armadillo report", rep["normals"]["k"] == 24 and rep["normals"]["orientation"] == "outward" and
          rep["output"]["vertices"] == 26002, json.dumps(rep["normals"])[:300])
    check("armadillo normals as custom normals", arm.data.has_custom_normals)

    # remesh.enet on the armadillo: an epsilon-net of 1500 vertices, closed, genus 0, with
    # its per-vertex _EPSILON back as an attribute.
    select_only(arm)
    check("remesh.enet on armadillo", bpy.ops.mesh.delone_remesh_enet(vertices=1500, hausdorff_samples=20000) == {"FINISHED"})
    rep = report_of(arm)["remesh"]
    check("remesh report", abs(rep["vertices"] - 1500) <= 15 and rep["topology_preserved"] and
          rep["topology_after"]["genus"] == 0, json.dumps(rep)[:300])
    check("remeshed vertices in Blender", abs(len(arm.data.vertices) - 1500) <= 15, str(len(arm.data.vertices)))
    check("_EPSILON attribute", "_EPSILON" in arm.data.attributes, str(list(arm.data.attributes.keys())))

    # A UV-mapped cube: Blender's exporter splits it at every seam; the engine welds it, remeshes
    # it closed and carries the UVs back, seams split, so its texture still maps: each output
    # face has the UV-to-area ratio of the cube face it lies on (the map is affine per face).
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    cube = bpy.context.active_object
    textured = bpy.data.materials.new("checker")
    textured.use_nodes = True
    image = bpy.data.images.new("checker", 64, 64)
    image.generated_type = "UV_GRID"
    node = textured.node_tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    textured.node_tree.links.new(node.outputs["Color"], textured.node_tree.nodes["Principled BSDF"].inputs["Base Color"])
    cube.data.materials.append(textured)
    def uv_ratios(me):
        uv = me.uv_layers.active.data
        out = []
        for poly in me.polygons:
            loops = list(poly.loop_indices)
            a, b, c = (me.vertices[me.loops[i].vertex_index].co for i in loops[:3])
            ua, ub, uc = (uv[i].uv for i in loops[:3])
            area3 = ((b - a).cross(c - a)).length / 2
            area2 = abs((ub - ua).x * (uc - ua).y - (ub - ua).y * (uc - ua).x) / 2
            centre = poly.center
            axis = max(range(3), key=lambda k: abs(centre[k]))
            out.append(((axis, centre[axis] > 0), area2 / max(area3, 1e-30), len(loops)))
        return out
    before = {key: ratio for key, ratio, _ in uv_ratios(cube.data)}
    check("remesh.enet on a UV-mapped cube", bpy.ops.mesh.delone_remesh_enet(vertices=600) == {"FINISHED"})
    rep = report_of(cube)
    check("cube welded and remeshed closed", rep["input_repair"]["welded_vertices"] > 0 and
          rep["remesh"]["topology_after"]["closed"] and rep["remesh"]["topology_after"]["components"] == 1,
          json.dumps(rep["remesh"]["topology_after"]))
    check("UVs came back", cube.data.uv_layers.active is not None and rep["remesh"]["attributes"]["carried"] >= 1,
          json.dumps(rep["remesh"]["attributes"]))
    after = uv_ratios(cube.data)
    worst = max(abs(r / before[key] - 1) for key, r, _ in after)
    check("the textured material stays", [m.name for m in cube.data.materials] == ["checker"],
          str([m.name for m in cube.data.materials]))
    check("texture still maps on every face", len(after) > 1000 and worst < 1e-3, f"{len(after)} faces, worst {worst:.2e}")

    # surface.mesh: an icosphere remeshed by restricted Delaunay refinement (mesh domain),
    # then the implicit torus and a user expression in place of it (the input is ignored).
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4, radius=1.0)
    ico = bpy.context.active_object
    check("surface.mesh on an icosphere", bpy.ops.mesh.delone_surface_mesh(size=0.05) == {"FINISHED"})
    rep = report_of(ico)["surface"]
    check("surface.mesh report", rep["closed"] and rep["manifold"] and rep["genus"] == 0 and
          rep["min_angle"] >= 30 - 1e-9 and rep["bad_facets"] == 0, json.dumps(rep)[:300])
    check("surface.mesh vertices in Blender", len(ico.data.vertices) == rep["vertices"], str(len(ico.data.vertices)))
    check("surface.mesh implicit torus",
          bpy.ops.mesh.delone_surface_mesh(domain="implicit", surface="torus") == {"FINISHED"})
    rep = report_of(ico)["surface"]
    check("implicit torus genus", rep["genus"] == 1 and rep["min_angle"] >= 30 - 1e-9, json.dumps(rep)[:300])
    check("surface.mesh expression", bpy.ops.mesh.delone_surface_mesh(
        domain="implicit", expression="x^2 + y^2 + z^2 - 0.25", bounding_radius=1.0) == {"FINISHED"})
    rep = report_of(ico)["surface"]
    check("expression sphere", rep["genus"] == 0 and rep["max_distance_to_surface"] <= 2.5 * rep["distance_bound"],
          json.dumps(rep)[:300])

    # voronoi.diagram (an operation the add-on has no code for): cells as face regions, shown as
    # face colours, one colour per cell.
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4, radius=1.0)
    cells = bpy.context.active_object
    check("voronoi.diagram operator registered", hasattr(bpy.types, "MESH_OT_delone_voronoi_diagram"))
    check("voronoi.diagram on an icosphere", bpy.ops.mesh.delone_voronoi_diagram(site_count=30) == {"FINISHED"})
    rep = report_of(cells)["voronoi"]
    me = cells.data
    region = me.attributes.get("_REGION")
    colour = me.color_attributes.get("REGION_colour")
    ids = [0] * len(me.polygons)
    if region is not None:
        region.data.foreach_get("value", ids)
    check("voronoi regions on the faces", region is not None and region.domain == "FACE" and
          len(set(ids)) == 30 == rep["cells"] and rep["orphan_cells"] == 0, json.dumps(rep)[:200])
    if colour is not None and region is not None:
        seen = {}
        same = True
        for poly in me.polygons:
            c = tuple(round(x, 5) for x in colour.data[poly.loop_indices[0]].color)
            same &= seen.setdefault(ids[poly.index], c) == c
        check("voronoi regions shown as face colours, one per cell", same and len(set(seen.values())) == 30)
    else:
        check("voronoi regions shown as face colours", False, "no REGION_colour attribute")

    # A new object instead of a new data-block (the preference).
    prefs.new_object = True
    count = len(bpy.data.objects)
    select_only(suzanne)
    bpy.ops.mesh.delone_normals_estimate(method="faces", feature_angle=30)
    check("result as a new object", len(bpy.data.objects) == count + 1)
    prefs.new_object = False

    # Plugins added later appear without add-on code; their attributes come back.
    prefs.plugin_path = TEST_PLUGINS
    bpy.ops.delone.refresh()
    check("new plugin operation registered", hasattr(bpy.types, "MESH_OT_delone_test_attributes"))
    select_only(suzanne)
    check("attributes operation", bpy.ops.mesh.delone_test_attributes() == {"FINISHED"})
    me = suzanne.data
    eps = me.attributes.get("_EPSILON")
    check("_EPSILON float attribute", eps is not None and eps.data_type == "FLOAT" and eps.domain == "POINT" and
          abs(eps.data[10].value - 5.0) < 1e-6)
    region = me.attributes.get("_REGION")
    check("_REGION face attribute", region is not None and region.domain == "FACE" and region.data[8].value == 1)
    check("region ids as a colour attribute", "REGION_colour" in me.color_attributes)

    # Cancelling mid-run leaves the scene untouched (the path Esc takes in the modal operator).
    select_only(suzanne)
    data_before, objects_before = suzanne.data.name, len(bpy.data.objects)
    op_cls = bpy.types.MESH_OT_delone_test_slow

    class Driver(operators._DeloneRun):
        delone_op = op_cls.delone_op
        seconds = 30.0
        messages = []

        def report(self, kind, message):
            self.messages.append((kind, message))

    d = Driver()
    d._start(bpy.context)
    time.sleep(1.0)
    t0 = time.time()
    d._job.cancel()
    code = d._job.wait()
    outcome = d._finish(bpy.context, code)
    check("cancel stops the engine quickly", code == 130 and time.time() - t0 < 5, f"code {code}")
    check("cancelled run reports and changes nothing", outcome == {"CANCELLED"} and suzanne.data.name == data_before and
          len(bpy.data.objects) == objects_before and "cancelled" in d.messages[-1][1])

    # A plugin that throws: an error in Blender, nothing else (the engine runs out of process).
    select_only(suzanne)
    data_before = suzanne.data.name
    expect_error("a throwing plugin becomes an error", lambda: bpy.ops.mesh.delone_test_throw(),
                 "failed with an exception: boom")
    check("throwing plugin leaves the mesh", suzanne.data.name == data_before)
    draw_funcs = [f.__module__ for f in getattr(bpy.types.VIEW3D_MT_object.draw, "_draw_funcs", [])]
    check("Delone in the Object menu", any(m.startswith("delone_addon") for m in draw_funcs), str(draw_funcs))
    draw_funcs = [f.__module__ for f in getattr(bpy.types.VIEW3D_MT_edit_mesh.draw, "_draw_funcs", [])]
    check("Delone in the Mesh menu", any(m.startswith("delone_addon") for m in draw_funcs), str(draw_funcs))

    # A bad parameter: the engine's message reaches the user, the mesh is untouched.
    bpy.ops.mesh.primitive_grid_add()
    grid = bpy.context.active_object
    before = grid.data.name
    expect_error("bad parameter gives the engine's message",
                 lambda: bpy.ops.mesh.delone_normals_estimate(method="faces", orientation="outward"),
                 "orientation 'outward' needs a closed triangle mesh; the input is open")
    check("failed run leaves the mesh", grid.data.name == before)

    # A textured glTF remeshed by the CLI opens in Blender's own importer with its texture:
    # the material, its image and the carried UVs.
    import numpy
    numpy.bool = bool  # Blender 3.4's importer on Debian's numpy 1.24 (HOSTS.md)
    bpy.ops.import_scene.gltf(filepath=REMESHED_TEXTURED_GLB)
    box = [o for o in bpy.context.selected_objects if o.type == "MESH"][0]
    images = [n.image for m in box.data.materials if m and m.use_nodes for n in m.node_tree.nodes
              if n.type == "TEX_IMAGE" and n.image is not None]
    check("remeshed textured glTF imports with its texture", len(images) == 1 and images[0].size[0] > 0 and
          box.data.uv_layers.active is not None and len(box.data.polygons) > 1000,
          f"{len(images)} images, uv {box.data.uv_layers.active}, {len(box.data.polygons)} faces")

    # A missing engine: a clear error, and the operations go away until it is found again.
    prefs.engine_path = "/nonexistent/delone"
    expect_error("missing engine is named", lambda: bpy.ops.delone.refresh(),
                 "Delone engine not found at '/nonexistent/delone'")
    check("no operators without an engine", not hasattr(bpy.types, "MESH_OT_delone_normals_estimate"))
    prefs.engine_path = ""
    bpy.ops.delone.refresh()
    check("operators back with the engine", hasattr(bpy.types, "MESH_OT_delone_normals_estimate"))


try:
    main()
except Exception:
    traceback.print_exc()
    failed += 1
print(f"blender: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
