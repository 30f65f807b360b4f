# Add-on preferences: where the engine is, and extra plugin folders.
import bpy

ADDON = __package__


class DelonePreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON

    engine_path: bpy.props.StringProperty(
        name="Engine",
        description="The delone command (or the folder holding bin/delone); empty: the engine bundled in the add-on, "
        "then delone on the PATH",
        subtype="FILE_PATH",
        default="",
    )
    plugin_path: bpy.props.StringProperty(
        name="Extra plugins",
        description="A folder of additional Delone plugins, searched before the installed ones",
        subtype="DIR_PATH",
        default="",
    )
    new_object: bpy.props.BoolProperty(
        name="Result as a new object",
        description="Put results in a new object instead of a new mesh data-block of the same object",
        default=False,
    )

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "engine_path")
        layout.prop(self, "plugin_path")
        layout.prop(self, "new_object")
        from . import engine

        try:
            layout.label(text="Engine: " + engine.find_cli(self))
            layout.label(text="Operations: " + ", ".join(op["id"] for op in engine.operations(self)))
        except engine.EngineError as e:
            layout.label(text=str(e), icon="ERROR")


def get(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(ADDON)
    return addon.preferences if addon else None


def register():
    bpy.utils.register_class(DelonePreferences)


def unregister():
    bpy.utils.unregister_class(DelonePreferences)
