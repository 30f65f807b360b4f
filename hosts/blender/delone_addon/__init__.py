# Delone for Blender: every operation of the Delone engine as an operator, with properties
# generated from the operation's JSON Schema. The engine runs out of process through the
# bundled `delone` CLI, so a crash in a plugin can never take Blender (and unsaved work) down.
bl_info = {
    "name": "Delone",
    "author": "Delone developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Object / Mesh > Delone, and the sidebar (N) > Delone",
    "description": "Epsilon-net remeshing, surface meshing, normals and measurements with certified guarantees",
    "category": "Mesh",
}

from . import engine, operators, preferences, ui  # noqa: E402


def register():
    preferences.register()
    operators.register()
    ui.register()


def unregister():
    ui.unregister()
    operators.unregister()
    preferences.unregister()
