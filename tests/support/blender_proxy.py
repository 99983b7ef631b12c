# Blender 3.4 as a real client of meshwave's proxy.glb (run headless:
#   blender -b --factory-startup --python tests/support/blender_proxy.py -- MODE IN [OUT]).
# MODE check: import IN and print, per mesh object, its vertex, face, boundary-edge and
#             non-manifold-edge counts as seen by Blender's bmesh.
# MODE lift:  import IN, lift the vertices in the top 15 % of the height (glTF +Y, Blender +Z)
#             by 10 % of the height, and export OUT with Blender's glTF exporter.
# Prints one line "MESHWAVE_JSON {...}".
import json
import sys

import numpy

numpy.bool = bool  # Blender 3.4's glTF importer uses the alias numpy 1.24 removed
import bmesh  # noqa: E402
import bpy  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
mode, source = args[0], args[1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=source)
objects = [o for o in bpy.context.scene.objects if o.type == "MESH"]
report = []
for ob in objects:
    bm = bmesh.new()
    bm.from_mesh(ob.data)
    report.append({"name": ob.name, "vertices": len(bm.verts), "faces": len(bm.faces),
                   "boundary_edges": sum(1 for e in bm.edges if e.is_boundary),
                   "non_manifold_edges": sum(1 for e in bm.edges if not e.is_manifold and not e.is_boundary)})
    bm.free()
if mode == "lift":
    mesh = objects[0].data
    heights = [v.co.z for v in mesh.vertices]
    top, low = max(heights), min(heights)
    for v in mesh.vertices:
        if v.co.z > top - 0.15 * (top - low):
            v.co.z += 0.1 * (top - low)
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.export_scene.gltf(filepath=args[2], export_format="GLB", export_normals=True,
                              export_texcoords=False, export_materials="NONE", export_yup=True)
print("MESHWAVE_JSON " + json.dumps(report))
