#!/usr/bin/env python3
"""Delone's MeshLab plugins in Debian's MeshLab 2020.09, headless (xvfb-run meshlabserver).

A private MeshLab prefix is made in a temporary folder (a copy of meshlabserver, links to
libmeshlab-common and the stock plugins) and Delone's plugins are linked into it by the installed
install-into-meshlab.sh, as a user would. Each script in this folder gives only what its test
sets; delone_meshlab_complete_script fills in the rest from the plugin itself, as meshlabserver
needs complete scripts. Outputs are checked independently of MeshLab with the `delone` CLI
(measure.quality) and by reading the PLY files MeshLab wrote.

usage: run_meshlab_tests.py (--install-from BUILD | --cli delone --plugins P/lib/delone/meshlab)
           --completer EXE --meshes DIR --points DIR --test-plugins DIR --validator DIR
"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
FAILURES = []


def check(condition, what):
    print(("ok   - " if condition else "FAIL - ") + what, flush=True)
    if not condition:
        FAILURES.append(what)
    return condition


def run(cmd, env=None, timeout=600):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                       timeout=timeout, errors="replace")
    return p.returncode, p.stdout


class MeshLab:
    def __init__(self, tmp, plugins, completer):
        self.prefix = os.path.join(tmp, "meshlab")
        arch = subprocess.run(["gcc", "-print-multiarch"], stdout=subprocess.PIPE, text=True).stdout.strip()
        stock = f"/usr/lib/{arch}/meshlab"
        libdir = os.path.join(self.prefix, "lib", arch, "meshlab")
        self.plugin_dir = os.path.join(libdir, "plugins")
        os.makedirs(self.plugin_dir)
        os.makedirs(os.path.join(self.prefix, "bin"))
        # meshlabserver finds its plugins from its own real path: a copy, not a link.
        shutil.copy2("/usr/bin/meshlabserver", os.path.join(self.prefix, "bin"))
        for f in os.listdir(stock):
            if f.startswith("libmeshlab-common"):
                os.symlink(os.path.join(stock, f), os.path.join(libdir, f))
        for f in os.listdir(os.path.join(stock, "plugins")):
            os.symlink(os.path.join(stock, "plugins", f), os.path.join(self.plugin_dir, f))
        rc, out = run([os.path.join(plugins, "install-into-meshlab.sh"), self.plugin_dir])
        check(rc == 0 and "libdelone_meshlab_filter.so" in out and "libdelone_meshlab_gltf.so" in out,
              "install-into-meshlab.sh links both plugins into MeshLab's plugin folder")
        self.filter_plugin = os.path.abspath(os.path.join(plugins, "libdelone_meshlab_filter.so"))
        self.completer = completer
        self.tmp = tmp

    def server(self, args, env=None):
        return run(["xvfb-run", "-a", os.path.join(self.prefix, "bin", "meshlabserver")] + args, env=env)

    def script(self, name, first_input, env=None):
        """The script `name` of this folder, completed for `first_input`."""
        out = os.path.join(self.tmp, "full_" + os.path.basename(first_input) + "_" + name)
        rc, text = run([self.completer, self.filter_plugin, first_input, os.path.join(HERE, name), out], env=env)
        if rc != 0:
            raise RuntimeError(f"completing {name}: {text}")
        return out

    def apply(self, name, inputs, output=None, mask=(), env=None):
        args = []
        for i in inputs:
            args += ["-i", i]
        if output:
            args += ["-o", output]
            if mask:
                args += ["-m"] + list(mask)
        args += ["-s", self.script(name, inputs[0], env)]
        return self.server(args, env)


def quality(cli, path):
    rc, out = run([cli, "run", "measure.quality", "-i", path, "--progress", "none"])
    if rc != 0:
        raise RuntimeError(f"measure.quality on {path}: {out}")
    return json.loads(out[out.index("{"):])


def read_ply(path):
    """Vertices (with their named properties) and faces (index lists plus properties)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header") + len(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", "replace").splitlines()
    fmt = next(line.split()[1] for line in header if line.startswith("format"))
    elements = []
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    sizes = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i", "uint": "I", "float": "f",
             "double": "d", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H", "int32": "i",
             "uint32": "I", "float32": "f", "float64": "d"}
    order = "<" if fmt == "binary_little_endian" else ">"
    body = data[end:]
    pos = 0
    tokens = body.split() if fmt == "ascii" else None
    result = {}
    for name, count, props in elements:
        rows = []
        for _ in range(count):
            row = {}
            for p in props:
                if p[0] == "list":
                    if tokens is not None:
                        n = int(tokens[pos]); pos += 1
                        row[p[-1]] = [int(tokens[pos + k]) for k in range(n)]; pos += n
                    else:
                        c = order + sizes[p[1]]
                        (n,) = struct.unpack_from(c, body, pos); pos += struct.calcsize(c)
                        c = order + sizes[p[2]] * n
                        row[p[-1]] = list(struct.unpack_from(c, body, pos)); pos += struct.calcsize(c)
                else:
                    if tokens is not None:
                        row[p[-1]] = float(tokens[pos]); pos += 1
                    else:
                        c = order + sizes[p[0]]
                        (row[p[-1]],) = struct.unpack_from(c, body, pos); pos += struct.calcsize(c)
            rows.append(row)
        result[name] = rows
    return result


def log_report(text, op):
    """The report fields the filter wrote to MeshLab's log (the last run of `op`)."""
    fields = {}
    lines = text.splitlines()
    start = max((i for i, l in enumerate(lines) if l.endswith(f"Delone {op} report:")), default=None)
    if start is None:
        return None
    for line in lines[start + 1:]:
        m = re.match(r"^  (\w+): (.*)$", line)
        if not m:
            break
        fields[m.group(1)] = json.loads(m.group(2))
    return fields


def main():
    ap = argparse.ArgumentParser()
    for a in ["completer", "meshes", "points", "test-plugins", "validator"]:
        ap.add_argument("--" + a, required=True)
    ap.add_argument("--install-from", help="a build tree: installed with cmake --install into a temporary prefix")
    ap.add_argument("--cli", help="the delone CLI (without --install-from)")
    ap.add_argument("--plugins", help="the folder holding the MeshLab plugins (without --install-from)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="delone-meshlab-")
    try:
        if a.install_from:
            prefix = os.path.join(tmp, "prefix")
            rc, out = run(["cmake", "--install", a.install_from, "--prefix", prefix])
            if not check(rc == 0, "cmake --install into a fresh prefix"):
                print(out)
                return 1
            a.cli = os.path.join(prefix, "bin", "delone")
            a.plugins = os.path.join(prefix, "lib", "delone", "meshlab")
            check(all(os.path.exists(os.path.join(a.plugins, f)) for f in
                      ["libdelone_meshlab_filter.so", "libdelone_meshlab_gltf.so", "install-into-meshlab.sh"]),
                  "cmake --install puts the MeshLab plugins and their install step in P/lib/delone/meshlab")
        tests(a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len(FAILURES)} failed" if FAILURES else "all MeshLab tests passed")
    return 1 if FAILURES else 0


def tests(a, tmp):
    ml = MeshLab(tmp, a.plugins, a.completer)
    cli = a.cli
    t = lambda name: os.path.join(tmp, name)

    # --- every engine operation is a filter, named by its title, with no MeshLab code for it
    rc, ops_json = run([cli, "ops", "--json"])
    ops = json.loads(ops_json)
    rc, out = ml.server(["-d", t("filters.txt")])
    listed = open(t("filters.txt")).read() if os.path.exists(t("filters.txt")) else ""
    for op in ops:
        check(f"Delone: {op['title']}" in listed, f"MeshLab lists the filter 'Delone: {op['title']}' ({op['id']})")
    # meshlabserver's dump lists each parameter's type and label: the schema's titles, each once.
    for op in ops:
        section = listed.split(f"Delone: {op['title']}")[-1].split("\\section")[0]
        titles = [p.get("title", k) for k, p in op["schema"].get("properties", {}).items()]
        missing = [x for x in titles if f"</TD> <TD> {x} </TD>" not in section]
        check(not missing, f"'Delone: {op['title']}' has a parameter for each of its {len(titles)} schema keys"
              + (f" (missing: {missing})" if missing else ""))
    env = dict(os.environ, DELONE_PLUGIN_PATH=os.path.join(a.test_plugins, "misbehaving"))
    rc, out = ml.server(["-d", t("filters_test.txt")], env=env)
    listed = open(t("filters_test.txt")).read()
    check("Delone: Echo" in listed and "Delone: Attributes" in listed,
          "an operation added to the engine (a test plugin) is a MeshLab filter with no MeshLab code")

    armadillo = os.path.join(a.meshes, "armadillo.off")
    fandisk = os.path.join(a.meshes, "fandisk.off")

    for mesh in [armadillo, fandisk]:
        base = os.path.basename(mesh)
        # --- remesh.enet: the count asked for, a closed manifold of the input's topology, the
        # reported 20-degree bound, and _EPSILON as vertex quality.
        out_ply = t(f"{base}_remesh.ply")
        rc, out = ml.apply("remesh.mlx", [mesh], out_ply, ["vq"])
        rep = log_report(out, "remesh.enet")
        if check(rc == 0 and os.path.exists(out_ply) and rep is not None, f"{base}: Delone: Epsilon-net remesh runs"):
            q = quality(cli, out_ply)
            r = rep["remesh"]
            check(3000 <= q["quality"]["vertices"] <= 3150, f"{base}: remesh has {q['quality']['vertices']} vertices (3000 asked)")
            check(q["topology"]["closed"] and q["topology"]["manifold"] and q["topology"]["genus"] == 0,
                  f"{base}: remesh output closed, manifold, genus 0")
            # The bound is 20 degrees but at the input's own sharper corners (reported exempt).
            exempt = r["angle_repair"]["corner_exempt"]
            check(r["guarantees_hold"] and abs(q["quality"]["min_angle"] - r["min_angle"]) < 1e-3 and
                  (q["quality"]["min_angle"] >= 20.0 - 1e-3 or exempt > 0),
                  f"{base}: remesh min angle {q['quality']['min_angle']:.2f} as reported "
                  f"(>= 20 but at {exempt} input corners)")
            check(r["hausdorff"]["relative"] < 0.01, f"{base}: remesh Hausdorff {r['hausdorff']['relative']:.4f} of the diagonal")
            ply = read_ply(out_ply)
            has_q = "quality" in ply["vertex"][0]
            check(has_q and all(abs(v["quality"]) > 0 for v in ply["vertex"]),
                  f"{base}: _EPSILON arrives as MeshLab's vertex quality")
            check(re.search(r"^\S*farthest point\S*.*Delone remesh.enet report:$", out, re.M) is not None,
                  f"{base}: MeshLab's progress follows the engine's stages")

        # --- surface.mesh with its defaults: certified closed at 30 degrees
        out_ply = t(f"{base}_surface.ply")
        rc, out = ml.apply("surface.mlx", [mesh], out_ply)
        rep = log_report(out, "surface.mesh")
        if check(rc == 0 and os.path.exists(out_ply) and rep is not None, f"{base}: Delone: Surface mesh runs"):
            q = quality(cli, out_ply)
            check(q["topology"]["closed"] and q["topology"]["manifold"] and q["topology"]["genus"] == 0,
                  f"{base}: surface mesh closed, manifold, genus 0")
            check(q["quality"]["min_angle"] >= 30.0 - 0.05, f"{base}: surface mesh min angle {q['quality']['min_angle']:.2f} >= 30")
            check(rep["surface"]["converged"] is True, f"{base}: surface.mesh reports converged")

        # --- normals.estimate on the mesh: unit normals written
        out_ply = t(f"{base}_normals.ply")
        rc, out = ml.apply("normals.mlx", [mesh], out_ply, ["vn"])
        rep = log_report(out, "normals.estimate")
        if check(rc == 0 and rep is not None and os.path.exists(out_ply), f"{base}: Delone: Estimate normals runs"):
            v = read_ply(out_ply)["vertex"]
            unit = all(abs((p["nx"] ** 2 + p["ny"] ** 2 + p["nz"] ** 2) ** 0.5 - 1) < 1e-3 for p in v)
            check(unit and len(v) > 0, f"{base}: {len(v)} unit normals")

        # --- measure.quality: the report in MeshLab's log
        rc, out = ml.apply("quality.mlx", [mesh])
        rep = log_report(out, "measure.quality")
        check(rc == 0 and rep is not None and rep["topology"]["closed"] and rep["topology"]["genus"] == 0,
              f"{base}: Delone: Mesh quality reports a closed genus-0 mesh in MeshLab's log")

        # --- mesh.repair: a clean mesh stays as it is
        out_ply = t(f"{base}_repair.ply")
        rc, out = ml.apply("repair.mlx", [mesh], out_ply)
        rep = log_report(out, "mesh.repair")
        if check(rc == 0 and rep is not None and os.path.exists(out_ply), f"{base}: Delone: Repair mesh runs"):
            q = quality(cli, out_ply)
            qi = quality(cli, mesh)
            check(q["quality"]["triangles"] == qi["quality"]["triangles"] and q["topology"]["closed"],
                  f"{base}: repair keeps a clean closed mesh's {qi['quality']['triangles']} triangles")

        # --- measure.hausdorff between the mesh and its remesh (two layers)
        rc, out = ml.apply("hausdorff.mlx", [t(f"{base}_remesh.ply"), mesh])
        rep = log_report(out, "measure.hausdorff")
        ok = rc == 0 and rep is not None and len(rep["inputs"]) == 2
        if check(ok, f"{base}: Delone: Hausdorff distance runs on two layers"):
            h = rep["hausdorff"]
            check(0 < h["relative"] < 0.01, f"{base}: Hausdorff to the remesh {h['relative']:.4f} of the diagonal")

    # --- a length as MeshLab shows it (absolute, RichAbsPerc) reaches the engine as the fraction
    # of the diagonal the schema asks for; the result replaces the current layer when asked.
    rc, out = ml.apply("surface_size_armadillo.mlx", [armadillo], t("size.ply"))
    rep = log_report(out, "surface.mesh")
    check(rc == 0 and rep is not None and abs(rep["params"]["size"] - 0.08) < 1e-6,
          f"armadillo: size 18.304 model units arrives as {rep['params']['size'] if rep else None} of the diagonal (0.08)")
    check(rc == 0 and "into layer 'armadillo.off'" in out, "NewLayer=false replaces the current mesh")

    # --- a bad parameter: the engine's message, a non-zero exit and no output
    out_ply = t("bad.ply")
    rc, out = ml.apply("bad_parameter.mlx", [armadillo], out_ply)
    check(rc != 0 and not os.path.exists(out_ply), "a bad parameter fails the script and writes nothing")
    check("parameter 'vertices' of 'remesh.enet': 1 is below the minimum 4" in out,
          "a bad parameter shows the engine's message")

    # --- a point set where triangles are needed: the engine's message
    points_ply = t("sphere_points.ply")
    run([cli, "convert", os.path.join(a.points, "sphere_1k.xyz"), points_ply])
    rc, out = ml.apply("quality.mlx", [points_ply], t("q.ply"))
    check(rc != 0 and not os.path.exists(t("q.ply")), "a filter needing triangles fails on a point set")
    check("'measure.quality' needs a triangle mesh, but the input is a point set" in out,
          "a filter needing triangles on a point set shows the engine's message")
    # ... and a point set filter works on it
    out_ply = t("points_normals.ply")
    rc, out = ml.apply("normals_points.mlx", [points_ply], out_ply, ["vn"])
    rep = log_report(out, "normals.estimate")
    if check(rc == 0 and rep is not None and os.path.exists(out_ply), "Delone: Estimate normals on a point set"):
        v = read_ply(out_ply)["vertex"]
        # the unit sphere: outward normals are the positions
        dots = [p["nx"] * p["x"] + p["ny"] * p["y"] + p["nz"] * p["z"] for p in v]
        dots = [d / max(1e-12, (p["x"] ** 2 + p["y"] ** 2 + p["z"] ** 2) ** 0.5) for d, p in zip(dots, v)]
        check(len(v) == 1050 and min(dots) > 0.95, f"point-set normals within 18 degrees of the sphere's (min cos {min(dots):.3f})")
        check(rep["params"].get("method") == "pca" and rep["params"].get("k") == 24,
              "an enum and an integer set in a script reach the engine")

    # --- operations from a test plugin: parameters of every kind, results as quality and colours
    rc, out = ml.apply("echo.mlx", [fandisk], t("echo.ply"), env=env)
    rep = log_report(out, "test.echo")
    check(rc == 0 and rep is not None and rep["echo"] == {"count": 7, "mode": "exact", "weights": [3, 4.5],
                                                           "flag": False, "ratio": 0.5},
          f"the echo operation gets the script's parameters: {rep['echo'] if rep else None}")
    rc, out = ml.apply("attributes.mlx", [fandisk], t("attributes.ply"), ["vq", "fc"], env=env)
    if check(rc == 0 and os.path.exists(t("attributes.ply")), "the attributes operation runs"):
        ply = read_ply(t("attributes.ply"))
        qs = [v["quality"] for v in ply["vertex"]]
        check(all(abs(q - 0.5 * i) <= 1e-3 * max(1, i) for i, q in enumerate(qs)), "_EPSILON is the vertex quality")
        colours = {}
        for i, f in enumerate(ply["face"]):
            colours.setdefault(i % 7, set()).add((f["red"], f["green"], f["blue"]))
        check(all(len(c) == 1 for c in colours.values()) and len({next(iter(c)) for c in colours.values()}) == 7,
              "_REGION becomes face colours: one colour per region, 7 regions 7 colours")
    rc, out = ml.apply("fails.mlx", [fandisk], t("fails.ply"), env=env)
    check(rc != 0 and "test.fail could not do it" in out and not os.path.exists(t("fails.ply")),
          "a failing operation shows the engine's message and writes nothing")

    # --- glTF import and export through the IO plugin
    glb, gltf = t("armadillo.glb"), t("armadillo.gltf")
    rc, out = ml.server(["-i", armadillo, "-o", glb, "-m", "vn"])
    rc2, out2 = ml.server(["-i", armadillo, "-o", gltf])
    check(os.path.exists(glb) and os.path.exists(gltf), "MeshLab exports .glb and .gltf")
    rc, out = run(["node", os.path.join(a.validator, "validate.mjs"), glb, gltf])
    check(rc == 0, "the exported glTF files pass the Khronos validator: " + out.strip().replace("\n", " | ")[:300])
    back = t("armadillo_back.ply")
    rc, out = ml.server(["-i", glb, "-o", back])
    if check(rc == 0 and os.path.exists(back), "MeshLab imports the .glb"):
        qa, qb = quality(cli, armadillo), quality(cli, back)
        check(qa["quality"]["vertices"] == qb["quality"]["vertices"] and
              qa["quality"]["triangles"] == qb["quality"]["triangles"] and qb["topology"]["closed"],
              "OFF -> MeshLab -> glb -> MeshLab -> PLY keeps every vertex and triangle")
        rc, out = run([cli, "run", "measure.hausdorff", "-i", armadillo, "-i", back, "--set", "samples=0",
                       "--progress", "none"])
        h = json.loads(out[out.index("{"):])["hausdorff"]
        check(h["relative"] < 1e-6, f"the round trip moves no vertex (Hausdorff {h['relative']:.2e} of the diagonal)")
    # a remesh result with quality and colours, exported as glb, is valid and keeps them
    rc, out = ml.apply("attributes.mlx", [fandisk], t("attributes.glb"), ["vq", "fc"], env=env)
    rc, vout = run(["node", os.path.join(a.validator, "validate.mjs"), t("attributes.glb")])
    check(rc == 0, "a glb with vertex quality and face colours passes the validator")
    rc, info = run([cli, "info", t("attributes.glb")])
    check("_quality" in info and "COLOR_0" in info, "the glb holds the quality (_quality) and the face colours (COLOR_0)")
    # a file that is not glTF: MeshLab's open fails with Delone's message
    bad = t("bad.glb")
    with open(bad, "wb") as f:
        f.write(b"glTF\x02\x00\x00\x00\x10\x00")
    rc, out = ml.server(["-i", bad, "-o", t("bad_out.ply")])
    check(rc != 0 and not os.path.exists(t("bad_out.ply")) and
          "Delone glTF: glTF '" + bad + "' is truncated: 10 bytes, shorter than a GLB header and its first chunk header (20)" in out,
          "a truncated .glb is refused with Delone's reader's message")
    infinite = "/usr/share/assimp/models/glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb"
    rc, out = ml.server(["-i", infinite, "-o", t("bad_out.ply")])
    check(rc != 0 and not os.path.exists(t("bad_out.ply")) and "POSITION 0 is not finite" in out,
          "a glb with infinite coordinates is refused, naming them")


if __name__ == "__main__":
    sys.exit(main())
