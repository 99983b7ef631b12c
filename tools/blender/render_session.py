# Renders the picture of docs/BLENDER.md headless: a glTF mesh imported,
# prepared with the add-on, one proxy vertex pulled up and the mesh updated,
# then the edited mesh (solid) and its wireframe proxy through
# Blender's Workbench engine.
#
#   PYTHONPATH=build/python blender -b --factory-startup \
#       --python tools/blender/render_session.py -- IN.gltf OUT.png [WIDTH HEIGHT]
import os
import sys

import numpy as np

np.bool = bool  # Blender 3.4's glTF importer uses the alias numpy 1.24 removed
import addon_utils  # noqa: E402
import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
source, output = args[0], args[1]
width, height = (int(args[2]), int(args[3])) if len(args) >= 4 else (800, 450)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
bpy.ops.wm.read_factory_settings(use_empty=True)
addon_utils.enable("meshwave_blender", default_set=True, handle_error=None)

bpy.ops.import_scene.gltf(filepath=source)
obj = next(o for o in bpy.context.selected_objects if o.type == "MESH")
bpy.context.view_layer.objects.active = obj
if bpy.ops.meshwave.prepare() != {"FINISHED"}:
    sys.exit(1)
proxy = bpy.data.objects[obj.name + ".proxy"]

# Pull the proxy's highest vertex straight up.
co = np.array([v.co for v in proxy.data.vertices])
low, high = co.min(axis=0), co.max(axis=0)
size = float(np.linalg.norm(high - low))
middle = 0.5 * (low + high)
k = int(np.argmax(co[:, 2]))  # the top of the drape
proxy.data.vertices[k].co.z += 0.15 * size
proxy.data.update()
if bpy.ops.meshwave.update() != {"FINISHED"}:
    sys.exit(1)
# The proxy as the viewport shows it, a wireframe: Workbench renders every
# object solid, so its edges become thin tubes (a Wireframe modifier) in orange.
proxy.hide_render = False  # the add-on keeps the proxy out of renders; here it is the point
wire = proxy.modifiers.new("wire", "WIREFRAME")
wire.thickness = 0.001 * size
wire.use_replace = True
wire.use_even_offset = False
proxy.color = (1.0, 0.42, 0.05, 1.0)
obj.color = (0.62, 0.72, 0.82, 1.0)

scene = bpy.context.scene
scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.light = "STUDIO"
scene.display.shading.color_type = "OBJECT"  # plain colours: a small PNG
scene.display.shading.show_cavity = False
scene.display.shading.show_shadows = False
scene.render.resolution_x, scene.render.resolution_y = width, height
scene.render.resolution_percentage = 100
scene.render.film_transparent = False
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGB"
scene.render.image_settings.compression = 100
world = bpy.data.worlds.new("meshwave")
world.color = (0.12, 0.12, 0.13)
scene.world = world

# A camera looking down at the mesh from the front, at its evaluated bounds.
bpy.context.view_layer.update()
corners = [o.matrix_world @ Vector(c) for o in (obj, proxy) for c in o.bound_box]
centre = sum(corners, Vector()) / len(corners)
extent = max((c - centre).length for c in corners)
camera_data = bpy.data.cameras.new("camera")
camera_data.lens = 50
camera = bpy.data.objects.new("camera", camera_data)
scene.collection.objects.link(camera)
direction = Vector((0.45, -1.0, 0.6)).normalized()
camera.location = centre + direction * extent * 3.2
target = centre - Vector((0.0, 0.0, 0.12 * extent))  # the drape below the pulled peak in the middle
camera.rotation_euler = (target - camera.location).to_track_quat("-Z", "Y").to_euler()
camera_data.clip_start, camera_data.clip_end = extent * 0.01, extent * 20
scene.camera = camera

scene.render.filepath = output
bpy.ops.render.render(write_still=True)
print(f"render_session: wrote {output} ({width} x {height})")
