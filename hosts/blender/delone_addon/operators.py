# One Blender operator per engine operation, generated from the operation's schema, plus a
# refresh operator. A run exports the selected object(s) as glTF, runs `delone run` out of
# process (modal: progress in the status bar and the window's progress indicator, Esc
# cancels), and brings the result back as a new mesh data-block (undoable) or a new object.
import json
import os
import shutil
import tempfile

import bpy

from . import engine, gltf_exchange, mesh_io, preferences, schema_props

_registered = []       # generated operator and property-group classes
_scene_props = []      # Scene attributes we added
engine_status = {"error": "", "operations": []}


def operator_idname(op_id):
    return "mesh.delone_" + op_id.replace(".", "_")


def summarize(report):
    """A one-line summary of a run's report for the Info log and the panel."""
    skip = {"operation", "plugin", "status", "message", "params", "inputs", "output", "timings"}
    parts = []
    out = report.get("output")
    if out:
        parts.append(f"{out['vertices']} vertices, {out['triangles']} triangles")

    def walk(prefix, value):
        if len(parts) >= 8:
            return
        if isinstance(value, dict):
            for k, v in value.items():
                walk(f"{prefix}{k}." if prefix or k else k, v)
        elif isinstance(value, bool) or isinstance(value, str):
            parts.append(f"{prefix.rstrip('.')}: {value}")
        elif isinstance(value, (int, float)):
            parts.append(f"{prefix.rstrip('.')}: {value:.4g}" if isinstance(value, float) else f"{prefix.rstrip('.')}: {value}")

    for key, value in report.items():
        if key not in skip:
            walk(key + ".", value)
    total = report.get("timings", {}).get("total")
    if total is not None:
        parts.append(f"{total:.2f} s")
    return "; ".join(parts)


class _DeloneRun:
    """Shared behaviour of the generated operators (the class attribute delone_op holds the
    operation's description from `delone ops --json`)."""

    delone_op = {}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def _start(self, context):
        op = self.delone_op
        prefs = preferences.get(context)
        obj = context.active_object
        self._mode = obj.mode
        if obj.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        others = [o for o in context.selected_objects if o is not obj and o.type == "MESH"]
        inputs = [obj] + others[: max(0, op["max_inputs"] - 1)]
        self._tmp = tempfile.mkdtemp(prefix="delone-blender-")
        paths = []
        for i, o in enumerate(inputs):
            path = os.path.join(self._tmp, f"input{i}.glb")
            # UVs go to the operations that carry attributes onto their output (those that
            # repair their input, which welds the UV seams); the others see the mesh as it is.
            carries = "repair" in op["schema"].get("properties", {})
            gltf_exchange.write_glb(path, *mesh_io.evaluated_world_mesh(context, o, with_uvs=carries))
            paths.append(path)
        self._output = os.path.join(self._tmp, "output.glb") if op["produces_mesh"] else ""
        self._report = os.path.join(self._tmp, "report.json")
        cmd = engine.base_command(prefs) + ["run", op["id"]]
        for p in paths:
            cmd += ["-i", p]
        if self._output:
            cmd += ["-o", self._output]
        cmd += ["--report", self._report, "--progress", "json"]
        for key, prop in op["schema"].get("properties", {}).items():
            cmd += ["--set", f"{key}={schema_props.cli_value(prop, getattr(self, key))}"]
        self._object_name = obj.name
        self._job = engine.Job(cmd)

    def _cleanup(self, context):
        shutil.rmtree(getattr(self, "_tmp", ""), ignore_errors=True)
        obj = bpy.data.objects.get(getattr(self, "_object_name", ""))
        mode = getattr(self, "_mode", "OBJECT")
        if obj is not None and mode != "OBJECT" and context.view_layer.objects.active is obj:
            bpy.ops.object.mode_set(mode=mode)

    def _finish(self, context, code):
        op = self.delone_op
        try:
            if code == 130:
                self.report({"WARNING"}, f"{op['id']}: cancelled; the scene is unchanged")
                return {"CANCELLED"}
            if code != 0:
                self.report({"ERROR"}, f"{op['id']} failed: {self._job.error() or f'exit code {code}'}")
                return {"CANCELLED"}
            with open(self._report) as f:
                report = json.load(f)
            obj = bpy.data.objects[self._object_name]
            summary = summarize(report)
            target = obj
            if self._output:
                result = gltf_exchange.read_glb(self._output)
                me = mesh_io.build_mesh(f"{obj.data.name}.{op['id'].split('.')[-1]}", result, obj.matrix_world)
                # The input's materials stay on the result (a remeshed textured model still shows
                # its texture, its UVs carried by the engine); every new face takes the first.
                for material in obj.data.materials:
                    me.materials.append(material)
                prefs = preferences.get(context)
                if prefs is not None and prefs.new_object:
                    target = bpy.data.objects.new(f"{obj.name} {op['title']}", me)
                    target.matrix_world = obj.matrix_world.copy()
                    for collection in obj.users_collection:
                        collection.objects.link(target)
                else:
                    # The old data-block stays in bpy.data, so undo restores it.
                    obj.data = me
            target["delone_report"] = json.dumps(report)
            target["delone_summary"] = summary
            for level, message in self._job.logs:
                if level in ("warning", "error"):
                    self.report({"WARNING"}, f"{op['id']}: {message}")
            self.report({"INFO"}, f"{op['id']}: {summary}")
            return {"FINISHED"}
        finally:
            self._cleanup(context)

    def _begin(self, context):
        """Starts the job; False (with the error reported) when it cannot start."""
        try:
            self._start(context)
            return True
        except (engine.EngineError, OSError, RuntimeError) as e:
            self.report({"ERROR"}, str(e))
            self._cleanup(context)
            return False

    def execute(self, context):
        if not self._begin(context):
            return {"CANCELLED"}
        return self._finish(context, self._job.wait())

    def invoke(self, context, event):
        if bpy.app.background:
            return self.execute(context)
        if not self._begin(context):
            return {"CANCELLED"}
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        return {"RUNNING_MODAL"}

    def _end_ui(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        if context.workspace:
            context.workspace.status_text_set(None)

    def modal(self, context, event):
        if event.type == "ESC":
            self._job.cancel()
            self._end_ui(context)
            self._cleanup(context)
            self.report({"WARNING"}, f"{self.delone_op['id']}: cancelled; the scene is unchanged")
            return {"CANCELLED"}
        if event.type == "TIMER":
            code = self._job.poll()
            context.window_manager.progress_update(int(100 * self._job.fraction))
            if context.workspace:
                context.workspace.status_text_set(
                    f"Delone {self.delone_op['title']}: {self._job.stage} {int(100 * self._job.fraction)}% (Esc cancels)")
            if code is not None:
                self._end_ui(context)
                return self._finish(context, code)
        return {"PASS_THROUGH"}


def _make_operator(op):
    idname = operator_idname(op["id"])
    class_name = "MESH_OT_delone_" + op["id"].replace(".", "_")
    description = op.get("description", "").split(". ")[0][:400]
    attrs = {
        "bl_idname": idname,
        "bl_label": op.get("title", op["id"]),
        "bl_description": description or op["id"],
        "bl_options": {"REGISTER", "UNDO"},
        "delone_op": op,
        "__annotations__": schema_props.annotations(op["schema"]),
    }
    return type(class_name, (_DeloneRun, bpy.types.Operator), attrs)


def _make_params(op):
    name = "DELONE_PG_" + op["id"].replace(".", "_")
    return type(name, (bpy.types.PropertyGroup,), {"__annotations__": schema_props.annotations(op["schema"])})


def params_attribute(op_id):
    return "delone_params_" + op_id.replace(".", "_")


class DELONE_OT_refresh(bpy.types.Operator):
    bl_idname = "delone.refresh"
    bl_label = "Refresh Delone operations"
    bl_description = "Ask the engine again for its operations (after changing the preferences or adding plugins)"

    def execute(self, context):
        unregister_generated()
        register_generated(refresh=True)
        if engine_status["error"]:
            self.report({"ERROR"}, engine_status["error"])
            return {"CANCELLED"}
        self.report({"INFO"}, f"Delone: {len(engine_status['operations'])} operations")
        return {"FINISHED"}


def register_generated(refresh=False):
    engine_status["error"] = ""
    engine_status["operations"] = []
    try:
        ops = engine.operations(preferences.get(), refresh=refresh)
    except engine.EngineError as e:
        engine_status["error"] = str(e)
        return
    for op in ops:
        op_cls, pg_cls = _make_operator(op), _make_params(op)
        bpy.utils.register_class(op_cls)
        bpy.utils.register_class(pg_cls)
        setattr(bpy.types.Scene, params_attribute(op["id"]), bpy.props.PointerProperty(type=pg_cls))
        _registered.extend([op_cls, pg_cls])
        _scene_props.append(params_attribute(op["id"]))
    engine_status["operations"] = ops


def unregister_generated():
    for attr in _scene_props:
        if hasattr(bpy.types.Scene, attr):
            delattr(bpy.types.Scene, attr)
    for cls in reversed(_registered):
        bpy.utils.unregister_class(cls)
    _registered.clear()
    _scene_props.clear()


def register():
    bpy.utils.register_class(DELONE_OT_refresh)
    register_generated()


def unregister():
    unregister_generated()
    bpy.utils.unregister_class(DELONE_OT_refresh)
