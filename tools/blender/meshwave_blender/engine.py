# The add-on's work without its user interface: finding the meshwave module,
# the sessions (one per prepared object), moving arrays between Blender
# meshes and numpy, and the filter an update uses. Operators, the panel and
# live mode (ui.py, live.py) call only this.
#
# Sessions live in SESSIONS, a module-level dict keyed by the object's name,
# not in Blender's data: a meshwave.EditSession holds GPU buffers and cannot
# be saved in a .blend. After reopening a file (or renaming the object) the
# object is prepared again.
import hashlib
import json
import os
import sys
import tempfile
import time

import numpy as np

ADDON_PACKAGE = __package__

# Options of meshwave.EditSession, in the order the panel shows them.
RESOLUTIONS = (64, 128, 256, 512, 1024, 2048, 4096)
DEFAULT_RESOLUTION = 256
SAMPLINGS = ("adaptive", "regular", "zhou", "adaptive-literal")
# Detail levels the panel offers gains for (1 = the finest); a level the
# session's decomposition lacks is skipped by the filter, so four always work.
GAIN_LEVELS = 4


class AddonError(Exception):
    """A failure to report to the user as it is (one line)."""


# ---------------------------------------------------------------- the module

_module = None


def module_path_preference():
    """The folder set in the add-on's preferences ('' when unset or not enabled as an add-on)."""
    try:
        import bpy
        addon = bpy.context.preferences.addons.get(ADDON_PACKAGE)
    except (ImportError, AttributeError):
        return ""
    if addon is None or addon.preferences is None:
        return ""
    return bpy.path.abspath(addon.preferences.module_path).strip()


def meshwave_module():
    """The meshwave Python module: from the preferences' folder when set, else
    from sys.path (PYTHONPATH). Raises AddonError saying where it looked."""
    global _module
    if _module is not None:
        return _module
    folder = module_path_preference()
    if folder:
        folder = os.path.normpath(folder)
        if not os.path.isdir(folder):
            raise AddonError(f"meshwave module folder {folder!r} (add-on preferences) does not exist")
        if folder not in sys.path:
            sys.path.insert(0, folder)
    try:
        import meshwave
    except ImportError as e:
        where = f"the folder {folder!r} of the add-on preferences or PYTHONPATH" if folder else \
            "PYTHONPATH (or set its folder in the add-on preferences)"
        raise AddonError(f"cannot import the meshwave Python module from {where}: {e}") from e
    _module = meshwave
    return meshwave


def forget_module():
    """Import again on next use (the preferences' folder changed)."""
    global _module
    _module = None


def error_text(e):
    """The one-line message of a meshwave error (the module's message as it
    is), or of anything else with its type, so the report never says less."""
    meshwave = _module
    if isinstance(e, AddonError) or (meshwave is not None and isinstance(e, meshwave.Error)):
        return str(e)
    return f"{type(e).__name__}: {e}"


# ---------------------------------------------------------------- arrays

def mesh_positions(mesh):
    """(V, 3) float64: the mesh's vertex positions in Blender's vertex order."""
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def mesh_triangles(mesh):
    """(F, 3) int32: the mesh's faces triangulated (Blender's own loop
    triangles, counter-clockwise as the faces are). The mesh keeps its faces:
    the triangulation is a runtime cache, not an edit."""
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri)
    return tri.reshape(-1, 3)


def write_positions(mesh, positions, shape_key=None):
    """Writes (V, 3) positions into the mesh (or into a shape key's data) with
    foreach_set; mesh.update() tags it so Blender recomputes its normals."""
    flat = np.ascontiguousarray(positions, dtype=np.float32).ravel()
    if shape_key is not None:
        shape_key.data.foreach_set("co", flat)
        if shape_key == shape_key.relative_key:  # the basis is also the mesh's own coordinates
            mesh.vertices.foreach_set("co", flat)
    else:
        mesh.vertices.foreach_set("co", flat)
    mesh.update()


def object_positions(obj):
    """(n, 3) float64 vertex positions of a mesh object in its own space,
    from its edit data while it is in edit mode (what the user sees)."""
    if obj.mode == "EDIT":
        import bmesh
        bm = bmesh.from_edit_mesh(obj.data)
        return np.array([v.co for v in bm.verts], dtype=np.float64).reshape(-1, 3)
    return mesh_positions(obj.data)


# ---------------------------------------------------------------- the filter

def filter_json(original_gains, deformation_gains):
    """A filter (docs/FILTERS.md "The JSON form") setting the gain of the detail
    bands of levels 1..GAIN_LEVELS (1 = the finest) on the mesh's own spectrum
    (original) and on the proxy's deformation; coarser levels and LL keep 1."""
    def rules(gains):
        return [{"gain": float(g), "levels": level, "bands": "details"}
                for level, g in enumerate(gains, start=1)]
    return {"original": rules(original_gains), "deformation": rules(deformation_gains)}


_filter_dir = None


def filter_file(description):
    """The path of a JSON file holding `description`, named by its content:
    the session reads a filter file again on every edit, so a file is never
    rewritten with other gains under the same name."""
    global _filter_dir
    if _filter_dir is None or not os.path.isdir(_filter_dir):
        _filter_dir = tempfile.mkdtemp(prefix="meshwave_blender_")
    text = json.dumps(description, sort_keys=True)
    path = os.path.join(_filter_dir, hashlib.sha1(text.encode()).hexdigest()[:16] + ".json")
    if not os.path.exists(path):
        with open(path, "w") as f:
            f.write(text)
    return path


def preset_string(preset, strength, use_strength):
    """The preset as edit() takes it: 'smooth-details=3' or just 'identity'."""
    if preset == "identity" or not use_strength:
        return preset
    if preset == "enhance-details":
        return f"{preset}={strength:g}"
    return f"{preset}={int(round(strength))}"


# ---------------------------------------------------------------- sessions

class Session:
    """One prepared object: the meshwave session built from its mesh, the
    name of its proxy object, and what the last update did."""

    def __init__(self, object_name, proxy_name, session, rest_positions, triangles, options):
        self.object_name = object_name
        self.proxy_name = proxy_name
        self.session = session
        self.rest_positions = rest_positions  # the mesh as prepared (Blender's order)
        self.triangles = triangles
        self.options = options  # resolution, sampling, backend
        self.vertex_count = len(rest_positions)
        self.proxy_count = len(session.proxy_positions())
        self.last_proxy = None  # the proxy positions the mesh now shows
        self.last_timing = {}  # seconds: read, edit, write, total
        self.edits = 0  # edits run (live mode's tests count them)
        self.pending = False  # live mode: a proxy change the throttle holds back
        self.live_error = ""  # live mode: the last update's error, for the panel

    def proxy_in_object_space(self, obj, proxy):
        """The proxy's positions in the object's space (the session's): its
        vertices through both objects' world matrices, so moving the proxy
        object moves the mesh as moving its vertices would."""
        positions = object_positions(proxy)
        if len(positions) != self.proxy_count:
            raise AddonError(f"proxy {proxy.name!r} has {len(positions)} vertices, the session's proxy "
                             f"{self.proxy_count}: its vertices may move but not be added or removed "
                             f"(prepare {obj.name!r} again)")
        if proxy.parent == obj and proxy.parent_type == "OBJECT":
            # The proxy made by prepare: a child of the object (so it follows
            # the object); its own transform is up to date before the depsgraph runs.
            relative = proxy.matrix_parent_inverse @ proxy.matrix_basis
        else:
            relative = obj.matrix_world.inverted_safe() @ proxy.matrix_world
        m = np.array(relative, dtype=np.float64)
        if not np.array_equal(m, np.eye(4)):
            positions = positions @ m[:3, :3].T + m[:3, 3]
        return positions

    def update(self, obj, proxy, filter_spec, shape_key=None, frames="world"):
        """Runs the edit for the proxy's current positions, the details moved in
        `frames` ("world" or "local"), and writes the result into the object's
        mesh. Returns the timing (seconds)."""
        if len(obj.data.vertices) != self.vertex_count:
            raise AddonError(f"{obj.name!r} has {len(obj.data.vertices)} vertices, {self.vertex_count} when "
                             f"prepared: prepare it again")
        if obj.mode == "EDIT":
            raise AddonError(f"{obj.name!r} is in edit mode: leave it (edit its proxy {proxy.name!r} instead)")
        start = time.perf_counter()
        positions = self.proxy_in_object_space(obj, proxy)
        read = time.perf_counter()
        if self.session.frames != frames:
            self.session.frames = frames
        result = self.session.edit(positions, filter=filter_spec)
        edited = time.perf_counter()
        write_positions(obj.data, result, shape_key)
        done = time.perf_counter()
        self.last_proxy = positions
        self.edits += 1
        self.last_timing = {"read": read - start, "edit": edited - read, "write": done - edited,
                            "total": done - start, "finished": done}
        return self.last_timing


SESSIONS = {}


def write_target(obj):
    """Where an update writes: the object's active shape key when its mesh has
    shape keys (the mesh's own coordinates would not show), else None (the
    mesh's vertices)."""
    if obj.data.shape_keys is None:
        return None
    return obj.active_shape_key or obj.data.shape_keys.reference_key


def session_for(obj):
    """The session of `obj` or of the object whose proxy `obj` is (None when neither)."""
    if obj is None:
        return None
    if obj.name in SESSIONS:
        return SESSIONS[obj.name]
    for s in SESSIONS.values():
        if s.proxy_name == obj.name:
            return s
    return None


def create_session(vertices, triangles, resolution, sampling, backend="gpu"):
    """A meshwave.EditSession from arrays (the GIL is released while it
    prepares, so this may run on a worker thread)."""
    meshwave = meshwave_module()
    return meshwave.EditSession(vertices, triangles, resolution=resolution, sampling=sampling, backend=backend)
