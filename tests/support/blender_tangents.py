# Blender 3.4 as an independent judge of the tangents meshwave writes (run headless:
#   blender -b --factory-startup --python tests/support/blender_tangents.py -- IN.glb).
# Imports IN with Blender's glTF importer, computes MikkTSpace tangents with
# Mesh.calc_tangents on its first uv map, and compares them, loop by loop, with
# the TANGENT attribute IN itself holds (read here from the .glb: float
# accessors of the BIN chunk), matched to Blender's vertices by position.
# Angles are measured in the tangent plane of Blender's loop normal.
# Prints one line "MESHWAVE_JSON {loops, median_degrees, p99_degrees, max_degrees, handedness_flips}".
import json
import math
import struct
import sys

import numpy

numpy.bool = bool  # Blender 3.4's glTF importer uses the alias numpy 1.24 removed
import bpy  # noqa: E402
from mathutils import Vector, kdtree  # noqa: E402

source = sys.argv[sys.argv.index("--") + 1:][0]
data = open(source, "rb").read()
(json_length,) = struct.unpack("<I", data[12:16])
gltf = json.loads(data[20:20 + json_length])
bin_chunk = data[20 + json_length + 8:]


def accessor(index):
    a = gltf["accessors"][index]
    view = gltf["bufferViews"][a["bufferView"]]
    width = {"VEC3": 3, "VEC4": 4}[a["type"]]
    assert a["componentType"] == 5126, "float accessors only"
    stride = view.get("byteStride", 4 * width)
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    return [struct.unpack_from("<%df" % width, bin_chunk, start + stride * i) for i in range(a["count"])]


attributes = gltf["meshes"][0]["primitives"][0]["attributes"]
positions = accessor(attributes["POSITION"])
tangents = accessor(attributes["TANGENT"])

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=source)
mesh = [o for o in bpy.context.scene.objects if o.type == "MESH"][0].data
mesh.calc_tangents(uvmap=mesh.uv_layers[0].name)
tree = kdtree.KDTree(len(positions))
for i, p in enumerate(positions):
    tree.insert((p[0], -p[2], p[1]), i)  # glTF +Y up to Blender +Z up
tree.balance()
angles = []
flips = 0
for loop in mesh.loops:
    _, i, _ = tree.find(mesh.vertices[loop.vertex_index].co)
    t = tangents[i]
    ours = Vector((t[0], -t[2], t[1]))
    n = loop.normal
    a = ours - n * ours.dot(n)
    b = loop.tangent - n * loop.tangent.dot(n)
    if a.length < 1e-9 or b.length < 1e-9:
        continue
    angles.append(math.degrees(math.acos(max(-1.0, min(1.0, a.normalized().dot(b.normalized()))))))
    if (t[3] > 0) != (loop.bitangent_sign > 0):
        flips += 1
angles.sort()


def quantile(q):
    return angles[min(len(angles) - 1, int(q * len(angles)))]


print("MESHWAVE_JSON " + json.dumps({"loops": len(angles), "median_degrees": quantile(0.5),
                                     "p99_degrees": quantile(0.99), "max_degrees": angles[-1],
                                     "handedness_flips": flips}))
