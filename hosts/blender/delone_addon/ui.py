# The Delone submenu (Object menu and edit-mode Mesh menu) and the sidebar (N) panel, both
# filled from the engine's operations, so a new plugin's operation appears without code here.
import json

import bpy

from . import operators


def _operation_items(self, context):
    return [(op["id"], op["title"], op.get("description", "")[:200]) for op in operators.engine_status["operations"]] or [
        ("none", "No operations", "The Delone engine was not found or has no plugins")]


class VIEW3D_MT_delone(bpy.types.Menu):
    bl_idname = "VIEW3D_MT_delone"
    bl_label = "Delone"

    def draw(self, context):
        layout = self.layout
        for op in operators.engine_status["operations"]:
            layout.operator(operators.operator_idname(op["id"]), text=op["title"])
        if operators.engine_status["error"]:
            layout.label(text=operators.engine_status["error"], icon="ERROR")
        layout.separator()
        layout.operator("delone.refresh")


def _menu_entry(self, context):
    self.layout.menu(VIEW3D_MT_delone.bl_idname)


class VIEW3D_PT_delone(bpy.types.Panel):
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Delone"
    bl_label = "Delone"

    def draw(self, context):
        layout = self.layout
        if operators.engine_status["error"]:
            layout.label(text=operators.engine_status["error"], icon="ERROR")
            layout.operator("delone.refresh")
            return
        scene = context.scene
        layout.prop(scene, "delone_operation", text="")
        op = next((o for o in operators.engine_status["operations"] if o["id"] == scene.delone_operation), None)
        if op is None:
            return
        params = getattr(scene, operators.params_attribute(op["id"]), None)
        if params is not None:
            for key in op["schema"].get("properties", {}):
                layout.prop(params, key)
        run = layout.operator(operators.operator_idname(op["id"]), text="Run " + op["title"], icon="PLAY")
        if params is not None:
            for key in op["schema"].get("properties", {}):
                setattr(run, key, getattr(params, key))
        obj = context.active_object
        if obj is not None and "delone_report" in obj:
            box = layout.box()
            report = json.loads(obj["delone_report"])
            box.label(text=f"Last run: {report.get('operation', '')} ({report.get('status', '')})")
            for part in str(obj.get("delone_summary", "")).split("; "):
                box.label(text=part)


def register():
    bpy.types.Scene.delone_operation = bpy.props.EnumProperty(name="Operation", items=_operation_items)
    bpy.utils.register_class(VIEW3D_MT_delone)
    bpy.utils.register_class(VIEW3D_PT_delone)
    bpy.types.VIEW3D_MT_object.append(_menu_entry)
    bpy.types.VIEW3D_MT_edit_mesh.append(_menu_entry)


def unregister():
    bpy.types.VIEW3D_MT_edit_mesh.remove(_menu_entry)
    bpy.types.VIEW3D_MT_object.remove(_menu_entry)
    bpy.utils.unregister_class(VIEW3D_PT_delone)
    bpy.utils.unregister_class(VIEW3D_MT_delone)
    del bpy.types.Scene.delone_operation
