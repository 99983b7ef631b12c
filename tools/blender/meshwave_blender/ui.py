# The add-on's Blender side: its preferences, the per-object settings, the
# operators meshwave.prepare, meshwave.update and meshwave.write_morph_target,
# and the N-panel (View3D sidebar, tab "meshwave"). The work itself is in
# engine.py; live mode in live.py.
import json
import threading
import time

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, PointerProperty, \
    StringProperty

from . import engine


def _forget_module(_self, _context):
    engine.forget_module()


class MeshwavePreferences(bpy.types.AddonPreferences):
    bl_idname = engine.ADDON_PACKAGE

    module_path: StringProperty(
        name="meshwave module folder",
        description="Folder holding the meshwave Python module (meshwave.cpython-*.so), e.g. the build's "
                    "build/python or an install's lib/python3/dist-packages; empty: PYTHONPATH",
        subtype="DIR_PATH", default="", update=_forget_module)
    backend: EnumProperty(
        name="Backend", description="Where sessions compute (for new sessions)",
        items=(("gpu", "GPU (Vulkan)", "Vulkan compute (Mesa's lavapipe where there is no GPU)"),
               ("cpu", "CPU", "The double-precision CPU reference (slower)")),
        default="gpu")

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "module_path")
        layout.prop(self, "backend")
        try:
            layout.label(text=f"meshwave {engine.meshwave_module().__version__} loaded", icon="CHECKMARK")
        except engine.AddonError as e:
            layout.label(text=str(e), icon="ERROR")


def backend_preference(context):
    addon = context.preferences.addons.get(engine.ADDON_PACKAGE)
    return addon.preferences.backend if addon is not None and addon.preferences is not None else "gpu"


_LEVEL_NAMES = ", ".join(f"{k}" for k in range(1, engine.GAIN_LEVELS + 1))


class MeshwaveSettings(bpy.types.PropertyGroup):
    """Per object (saved in the .blend): how it is prepared and edited."""
    resolution: EnumProperty(
        name="Resolution", description="Sampling grid side N (N x N samples); applies at the next Prepare",
        items=[(str(n), f"{n}²", f"{n} x {n} samples") for n in engine.RESOLUTIONS],
        default=str(engine.DEFAULT_RESOLUTION))
    sampling: EnumProperty(
        name="Sampling", description="Sampling of the parameterization (docs/SAMPLING.md); applies at the next "
                                     "Prepare",
        items=[(s, s, "") for s in engine.SAMPLINGS], default="adaptive")
    frames: EnumProperty(
        name="Frames", description="How the mesh's details move with the proxy (docs/FILTERS.md \"Frames\")",
        items=[("world", "World", "Added in xyz, as the paper's synthesis does: turned proxy parts move "
                                  "their details without turning them"),
               ("local", "Local", "Turned with the proxy's local frames: a rigid motion of the proxy moves "
                                  "the mesh rigidly (bending, turning parts)")],
        default="world")
    filter_mode: EnumProperty(
        name="Filter", description="How an update carries the proxy's move to the mesh (docs/FILTERS.md)",
        items=[("smooth-deformation", "Smooth deformation", "The move, without the proxy's creases; details kept"),
               ("identity", "Identity", "The move as it is (the proxy's creases included)"),
               ("enhance-details", "Enhance details", "The move, smoothed, and the mesh's details amplified"),
               ("smooth-details", "Smooth details", "The move, smoothed, and the mesh's details smoothed away"),
               ("CUSTOM", "Gains per band", "The gains of the detail bands per level, set below")],
        default="smooth-deformation")
    strength: FloatProperty(
        name="K", description="The preset's K (levels smoothed, or the gain of enhance-details); "
                              "0: the preset's default",
        default=0.0, min=0.0, soft_max=6.0, step=100)
    original_gains: FloatVectorProperty(
        name="Mesh details", size=engine.GAIN_LEVELS, default=(1.0,) * engine.GAIN_LEVELS, min=0.0, soft_max=4.0,
        description=f"Gain on the mesh's own details, levels {_LEVEL_NAMES} (1 = the finest)")
    deformation_gains: FloatVectorProperty(
        name="Deformation", size=engine.GAIN_LEVELS, default=(0.0, 0.0, 0.0, 1.0), min=0.0, soft_max=2.0,
        description=f"Gain on the proxy's deformation, levels {_LEVEL_NAMES} (1 = the finest; 0 smooths the "
                    f"proxy's creases away)")
    live: BoolProperty(
        name="Live", description="Update the mesh while the proxy's vertices move (throttled to what the "
                                 "machine keeps up with)",
        default=False)


def filter_for(settings):
    """The filter edit() takes for the panel's settings: a preset string, or
    the JSON of the gains per band (inline; update writes it to a file)."""
    if settings.filter_mode == "CUSTOM":
        return json.dumps(engine.filter_json(settings.original_gains, settings.deformation_gains), sort_keys=True)
    return engine.preset_string(settings.filter_mode, settings.strength, settings.strength > 0)


def resolve_filter(text):
    """A preset or a filter JSON path as it is; inline JSON (starting with '{')
    written to a file named by its content."""
    text = text.strip()
    if text.startswith("{"):
        try:
            description = json.loads(text)
        except json.JSONDecodeError as e:
            raise engine.AddonError(f"filter: not valid JSON: {e}") from e
        return engine.filter_file(description)
    return text


def target_and_session(context):
    """(object, session) for the active object or the object whose proxy is
    active; raises AddonError saying what is missing."""
    active = context.active_object
    if active is None:
        raise engine.AddonError("no active object")
    session = engine.session_for(active)
    if session is None:
        raise engine.AddonError(f"{active.name!r} is not prepared: run meshwave Prepare on it first")
    obj = bpy.data.objects.get(session.object_name)
    proxy = bpy.data.objects.get(session.proxy_name)
    if obj is None or proxy is None:
        raise engine.AddonError(f"the object or proxy of the session ({session.object_name!r}, "
                                f"{session.proxy_name!r}) no longer exists: prepare it again")
    return obj, proxy, session


def _status(context, text):
    """Status bar text (none in background mode, where there is no window)."""
    workspace = getattr(context, "workspace", None)
    if workspace is not None and not bpy.app.background:
        workspace.status_text_set(text)
    elif text:
        print(text)


def _replace_proxy(context, obj, session):
    """The proxy as an object `<object>.proxy`: a wireframe child of the object
    with its world matrix. An earlier proxy of this object is replaced."""
    name = f"{obj.name}.proxy"
    old = bpy.data.objects.get(name)
    if old is not None:
        if old.get("meshwave_proxy_of") != obj.name:
            raise engine.AddonError(f"an object named {name!r} exists and is not this object's proxy: "
                                    f"rename it to prepare {obj.name!r}")
        old_mesh = old.data
        bpy.data.objects.remove(old)
        if old_mesh.users == 0:
            bpy.data.meshes.remove(old_mesh)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(session.proxy_positions().tolist(), [], session.proxy_triangles().tolist())
    mesh.update()
    proxy = bpy.data.objects.new(name, mesh)
    proxy["meshwave_proxy_of"] = obj.name
    for collection in obj.users_collection or (context.scene.collection,):
        collection.objects.link(proxy)
    proxy.parent = obj  # follows the object; same world matrix
    proxy.matrix_parent_inverse.identity()
    proxy.matrix_basis.identity()
    proxy.matrix_world = obj.matrix_world.copy()
    proxy.display_type = "WIRE"
    proxy.show_in_front = True
    proxy.hide_render = True  # a handle for editing, not part of the scene's picture
    return proxy


class MESHWAVE_OT_prepare(bpy.types.Operator):
    """Build a meshwave session from the active mesh (triangulated for the session only) and add its proxy"""
    bl_idname = "meshwave.prepare"
    bl_label = "Prepare"
    bl_options = {"REGISTER", "UNDO"}

    keep_custom_normals: BoolProperty(
        name="Keep Custom Normals", default=False,
        description="Keep the mesh's custom split normals (a glTF import's): they are the unedited surface's "
                    "and cost Blender about 0.1 s per update of a 100k-triangle mesh; cleared, Blender "
                    "computes the normals of the edited surface")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def _start(self, context):
        """Reads the mesh; returns the arguments of the session."""
        obj = context.active_object
        if obj.get("meshwave_proxy_of"):
            raise engine.AddonError(f"{obj.name!r} is the proxy of {obj['meshwave_proxy_of']!r}: prepare that")
        if obj.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        settings = obj.meshwave
        self.object_name = obj.name
        self.normals_note = ""
        if obj.data.has_custom_normals and not self.keep_custom_normals:
            # The importer turned auto smooth on only to carry the file's normals.
            with context.temp_override(object=obj, active_object=obj):
                bpy.ops.mesh.customdata_custom_splitnormals_clear()
            obj.data.use_auto_smooth = False
            self.normals_note = "; its custom normals cleared (Blender's follow the edits)"
        self.vertices = engine.mesh_positions(obj.data)
        self.triangles = engine.mesh_triangles(obj.data)
        if len(self.triangles) == 0:
            raise engine.AddonError(f"{obj.name!r} has no faces to edit")
        self.session_options = {"resolution": int(settings.resolution), "sampling": settings.sampling,
                        "backend": backend_preference(context)}
        engine.meshwave_module()  # a missing module is reported before any work
        self.status_line = (f"meshwave: preparing {obj.name!r} ({len(self.vertices)} vertices, "
                      f"N = {self.session_options['resolution']}, {self.session_options['sampling']})")

    def _finish(self, context, session):
        obj = bpy.data.objects.get(self.object_name)
        if obj is None:
            raise engine.AddonError(f"{self.object_name!r} was removed while it was prepared")
        proxy = _replace_proxy(context, obj, session)
        entry = engine.Session(obj.name, proxy.name, session, self.vertices, self.triangles, self.session_options)
        entry.last_proxy = entry.proxy_in_object_space(obj, proxy)  # what the mesh shows now
        engine.SESSIONS[obj.name] = entry
        for o in context.view_layer.objects:
            o.select_set(False)
        proxy.select_set(True)
        context.view_layer.objects.active = proxy
        self.report({"INFO"}, f"meshwave: {obj.name!r} prepared, proxy {proxy.name!r} "
                              f"({entry.proxy_count} vertices){self.normals_note}")

    def execute(self, context):
        """The synchronous way (scripts, background mode): Blender waits."""
        wm = context.window_manager
        wm.progress_begin(0, 3)
        try:
            self._start(context)
            _status(context, self.status_line)
            wm.progress_update(1)
            session = engine.create_session(self.vertices, self.triangles, **self.session_options)
            wm.progress_update(2)
            self._finish(context, session)
            wm.progress_update(3)
            return {"FINISHED"}
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(e))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
            _status(context, None)

    def invoke(self, context, event):
        """From the panel: the session prepares on a thread (the module
        releases the GIL) while the status bar counts the seconds."""
        try:
            self._start(context)
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(e))
            return {"CANCELLED"}
        self.result = {}
        self.began = time.perf_counter()

        def work():
            try:
                self.result["session"] = engine.create_session(self.vertices, self.triangles, **self.session_options)
            except Exception as e:  # reported by modal() on the main thread
                self.result["error"] = e

        self.thread = threading.Thread(target=work, daemon=True)
        self.thread.start()
        wm = context.window_manager
        self.timer = wm.event_timer_add(0.2, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        wm = context.window_manager
        elapsed = time.perf_counter() - self.began
        if self.thread.is_alive():
            _status(context, f"{self.status_line}: {elapsed:.1f} s")
            wm.progress_update(int(100 * (1 - 1 / (1 + elapsed / 5))))  # no known end: approaches 100
            return {"RUNNING_MODAL"}
        wm.event_timer_remove(self.timer)
        wm.progress_end()
        _status(context, None)
        try:
            if "error" in self.result:
                raise self.result["error"]
            self._finish(context, self.result["session"])
            return {"FINISHED"}
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(e))
            return {"CANCELLED"}


class MESHWAVE_OT_update(bpy.types.Operator):
    """Edit the mesh to follow its proxy's current vertex positions"""
    bl_idname = "meshwave.update"
    bl_label = "Update"
    bl_options = {"REGISTER", "UNDO"}

    filter: StringProperty(
        name="Filter", default="smooth-deformation",
        description="A preset (identity, smooth-deformation[=K], enhance-details[=K], smooth-details[=K]), "
                    "the path of a filter JSON file, or filter JSON itself (docs/FILTERS.md)")

    @classmethod
    def poll(cls, context):
        return engine.session_for(context.active_object) is not None

    def execute(self, context):
        try:
            obj, proxy, session = target_and_session(context)
            timing = session.update(obj, proxy, resolve_filter(self.filter), engine.write_target(obj),
                                    frames=obj.meshwave.frames)
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"meshwave: {obj.name!r} updated in {1e3 * timing['total']:.0f} ms "
                              f"(edit {1e3 * timing['edit']:.0f} ms, into Blender {1e3 * timing['write']:.0f} ms)")
        return {"FINISHED"}


class MESHWAVE_OT_write_morph_target(bpy.types.Operator):
    """Keep the edited shape as a shape key (a glTF morph target on export) and the mesh as prepared"""
    bl_idname = "meshwave.write_morph_target"
    bl_label = "Write as Morph Target"
    bl_options = {"REGISTER", "UNDO"}

    name: StringProperty(name="Name", default="meshwave", description="Name of the new shape key")

    @classmethod
    def poll(cls, context):
        return engine.session_for(context.active_object) is not None

    def execute(self, context):
        try:
            obj, _proxy, session = target_and_session(context)
            if obj.mode != "OBJECT":
                raise engine.AddonError(f"{obj.name!r} is in edit mode: leave it first")
            mesh = obj.data
            if len(mesh.vertices) != session.vertex_count:
                raise engine.AddonError(f"{obj.name!r} has {len(mesh.vertices)} vertices, {session.vertex_count} "
                                        f"when prepared: prepare it again")
            source = engine.write_target(obj)  # where the updates wrote the edited shape
            edited = engine.mesh_positions(mesh) if source is None else _key_positions(source)
            if mesh.shape_keys is None:
                basis = obj.shape_key_add(name="Basis", from_mix=False)
                basis.data.foreach_set("co", session.rest_positions.astype("float32").ravel())
                source = basis
            key = obj.shape_key_add(name=self.name, from_mix=False)
            key.data.foreach_set("co", edited.astype("float32").ravel())
            key.value = 1.0
            if source == mesh.shape_keys.reference_key:
                # The edits went into the mesh itself: it goes back to the shape it was prepared from.
                engine.write_positions(mesh, session.rest_positions, source)
            else:
                # The edits went into another shape key: they move to the new one
                # (both at once would add the edit twice), that key back to its basis.
                engine.write_positions(mesh, _key_positions(source.relative_key), source)
            obj.active_shape_key_index = list(mesh.shape_keys.key_blocks).index(key)
            mesh.update()
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(e))
            return {"CANCELLED"}
        self.report({"INFO"}, f"meshwave: shape key {key.name!r} written on {obj.name!r}")
        return {"FINISHED"}


def _key_positions(key):
    import numpy as np
    co = np.empty(len(key.data) * 3, dtype=np.float32)
    key.data.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


class VIEW3D_PT_meshwave(bpy.types.Panel):
    bl_label = "meshwave"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "meshwave"

    def draw(self, context):
        layout = self.layout
        try:
            engine.meshwave_module()
        except engine.AddonError as e:
            layout.label(text="meshwave module not found", icon="ERROR")
            layout.label(text=str(e))
            return
        active = context.active_object
        session = engine.session_for(active)
        obj = bpy.data.objects.get(session.object_name) if session else active
        if obj is None or obj.type != "MESH":
            layout.label(text="Select a mesh object")
            return
        settings = obj.meshwave
        box = layout.box()
        box.label(text=obj.name, icon="MESH_DATA")
        box.prop(settings, "resolution")
        box.prop(settings, "sampling")
        box.operator("meshwave.prepare", text="Prepare Again" if session else "Prepare", icon="MOD_LATTICE")
        if session is None:
            return
        prepared = session.options
        if (int(settings.resolution), settings.sampling) != (prepared["resolution"], prepared["sampling"]):
            box.label(text=f"prepared at {prepared['resolution']}², {prepared['sampling']}", icon="INFO")
        box.label(text=f"{session.vertex_count} vertices, proxy {session.proxy_count}")

        box = layout.box()
        box.prop(settings, "frames", expand=True)
        box.prop(settings, "filter_mode")
        if settings.filter_mode == "CUSTOM":
            col = box.column(align=True)
            col.label(text="Mesh details, levels 1 (finest)..4")
            for k in range(engine.GAIN_LEVELS):
                col.prop(settings, "original_gains", index=k, text=f"level {k + 1}", slider=True)
            col = box.column(align=True)
            col.label(text="Deformation, levels 1 (finest)..4")
            for k in range(engine.GAIN_LEVELS):
                col.prop(settings, "deformation_gains", index=k, text=f"level {k + 1}", slider=True)
        elif settings.filter_mode != "identity":
            box.prop(settings, "strength", text="K (0: the preset's)")
        row = box.row(align=True)
        op = row.operator("meshwave.update", icon="FILE_REFRESH")
        op.filter = filter_for(settings)
        row.prop(settings, "live", toggle=True, icon="PLAY" if not settings.live else "PAUSE")
        if session.last_timing:
            t = session.last_timing
            box.label(text=f"last {1e3 * t['total']:.0f} ms: edit {1e3 * t['edit']:.0f}, "
                           f"transfer {1e3 * (t['read'] + t['write']):.0f}")
        if session.live_error:
            box.label(text=session.live_error, icon="ERROR")
        layout.operator("meshwave.write_morph_target", icon="SHAPEKEY_DATA")


CLASSES = (MeshwavePreferences, MeshwaveSettings, MESHWAVE_OT_prepare, MESHWAVE_OT_update,
           MESHWAVE_OT_write_morph_target, VIEW3D_PT_meshwave)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.meshwave = PointerProperty(type=MeshwaveSettings)


def unregister():
    del bpy.types.Object.meshwave
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
