# meshwave for Blender: edit a mesh through its coarse proxy in the wavelet
# domain (docs/BLENDER.md). Prepare builds a meshwave session from the active
# mesh object and adds its proxy; moving the proxy's vertices and Update (or
# live mode) carry the move to the mesh with its details intact.
#
# Needs the meshwave Python module (python/, docs/PYTHON.md), found through
# the add-on's preferences (its folder) or PYTHONPATH. Blender 3.4 with
# Debian's python3.11 and numpy, the Python the module is built for.
bl_info = {
    "name": "meshwave",
    "author": "meshwave developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > meshwave",
    "description": "Edit a mesh through its coarse proxy in the wavelet domain, with its details kept",
    "category": "Mesh",
}

if "engine" in locals():  # F8 / script reload: pick up edited modules
    import importlib
    engine = importlib.reload(engine)  # noqa: F821
    ui = importlib.reload(ui)  # noqa: F821
    live = importlib.reload(live)  # noqa: F821
else:
    from . import engine, live, ui


def register():
    ui.register()
    live.register()


def unregister():
    live.unregister()
    ui.unregister()
    # The sessions hold GPU memory and refer to classes that are gone now.
    engine.SESSIONS.clear()
