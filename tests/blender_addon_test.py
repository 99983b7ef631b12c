#!/usr/bin/env python3
"""Tests of the Blender add-on (tools/blender/meshwave_blender, docs/BLENDER.md),
in headless Blender 3.4:

    blender -b --factory-startup --python tests/blender_addon_test.py -- [-v] [Class[.test]...]

Run with plain python3 (as ctest does: tests/CMakeLists.txt), the script
starts that Blender itself (MESHWAVE_BLENDER or `blender` on PATH), fails on
any Vulkan validation message in its output, and exits 77 (ctest's skip)
with a message when there is no Blender.

Grid (a generated bumpy grid of quads, no shared data): the object keeps its
faces, live mode runs an edit on a proxy change and only then (and its
throttle defers, not drops, a change), errors are reported with the module's
one-line message, morph targets.
SheenCloth (../shared/data/SheenCloth, skipped with a message where it is
absent): a translated proxy through the identity filter translates the mesh;
one moved proxy vertex gives what the Python module's edit of the same arrays
gives; the time of an update at the default resolution.
Closed: a torus (cut into discs by the module) translates with its proxy.
Unregister (last): no handler, timer, property or operator is left behind.

Environment: PYTHONPATH or MESHWAVE_PYTHON_MODULE_DIR at the built module
(build/python), MESHWAVE_SHARED_DATA (default: ../shared/data beside the
checkout), MESHWAVE_VALIDATION=1 under ctest.
"""
import os
import shutil
import subprocess
import sys

SOURCE_DIR = os.environ.get("MESHWAVE_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SKIP = 77  # ctest's SKIP_RETURN_CODE for this test
VALIDATION_MARK = "meshwave: vulkan validation"

try:
    import bpy
except ImportError:
    bpy = None


def launch_blender(args):
    """Plain python3: run this file in headless Blender and judge its output."""
    blender = os.environ.get("MESHWAVE_BLENDER") or shutil.which("blender")
    if not blender:
        print("SKIP: blender_addon_test needs Blender 3.4 (`blender` on PATH, installed by tools/setup.sh, "
              "or MESHWAVE_BLENDER); not found")
        return SKIP
    command = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", os.path.abspath(__file__), "--", *args]
    run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    validation = 0
    for line in run.stdout:
        sys.stdout.write(line)
        validation += VALIDATION_MARK in line
    code = run.wait()
    if validation:
        print(f"FAIL: {validation} Vulkan validation message(s) in Blender's output")
        return code or 1
    return code


if bpy is None:
    sys.exit(launch_blender(sys.argv[1:]))

# ---------------------------------------------------------------- inside Blender
import statistics  # noqa: E402
import time  # noqa: E402
import unittest  # noqa: E402
from types import SimpleNamespace  # noqa: E402

import numpy as np  # noqa: E402

np.bool = bool  # Blender 3.4's glTF importer uses the alias numpy 1.24 removed
import addon_utils  # noqa: E402

sys.dont_write_bytecode = True  # the add-on is imported from the source tree: leave no __pycache__ there
if os.environ.get("MESHWAVE_PYTHON_MODULE_DIR"):
    sys.path.insert(0, os.environ["MESHWAVE_PYTHON_MODULE_DIR"])
sys.path.insert(0, os.path.join(SOURCE_DIR, "tools", "blender"))

ADDON = "meshwave_blender"
SPEED_BUDGET_S = 0.060  # issue 21: an update of SheenCloth at the default resolution, median of 5


def shared_data(name):
    """Path of ../shared/data/<name> (MESHWAVE_SHARED_DATA overrides the folder), or None when absent."""
    folder = os.environ.get("MESHWAVE_SHARED_DATA") or os.path.join(SOURCE_DIR, "..", "shared", "data")
    path = os.path.join(folder, name)
    return path if os.path.exists(path) else None


def positions(obj_or_mesh):
    mesh = getattr(obj_or_mesh, "data", obj_or_mesh)
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def evaluated_positions(obj):
    """The object's mesh as Blender shows it (shape keys applied)."""
    bpy.context.view_layer.update()
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    try:
        return positions(mesh)
    finally:
        evaluated.to_mesh_clear()


def set_positions(obj, points):
    obj.data.vertices.foreach_set("co", np.asarray(points, dtype=np.float32).ravel())
    obj.data.update()


def diagonal(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def activate(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def addon():
    import meshwave_blender
    return meshwave_blender


def engine_levels():
    return addon().engine.GAIN_LEVELS


class RecordingLayout:
    """Stands in for a panel's UILayout: records labels, properties and
    operators (each operator's properties as set by the panel)."""

    def __init__(self, log):
        self.log = log

    def label(self, text="", icon="NONE"):
        self.log.append(("label", text))

    def prop(self, data, name, **_options):
        getattr(data, name)  # the property exists
        self.log.append(("prop", name))

    def operator(self, idname, **_options):
        properties = SimpleNamespace()
        self.log.append(("operator", idname, properties))
        return properties

    def box(self):
        return self

    def row(self, **_options):
        return self

    def column(self, **_options):
        return self


class Grid(unittest.TestCase):
    """A bumpy 48 x 48 grid of quads, prepared once at N = 64 (regular sampling: fast)."""

    @classmethod
    def setUpClass(cls):
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=48, y_subdivisions=48, size=2.0)
        cls.obj = bpy.context.active_object
        cls.obj.name = "Grid"
        cls.obj.location = (3.0, 0.0, 0.5)  # not at the origin: the proxy's world matrix must follow
        p = positions(cls.obj)
        p[:, 2] = 0.15 * np.sin(3 * p[:, 0]) * np.cos(2 * p[:, 1]) + 0.01 * np.sin(25 * p[:, 0])
        set_positions(cls.obj, p)
        cls.faces = len(cls.obj.data.polygons)
        cls.obj.meshwave.resolution = "64"
        cls.obj.meshwave.sampling = "regular"
        activate(cls.obj)
        bpy.ops.meshwave.prepare()
        cls.proxy = bpy.data.objects["Grid.proxy"]
        cls.session = addon().engine.SESSIONS["Grid"]
        cls.rest = positions(cls.obj)
        cls.proxy_rest = positions(cls.proxy)

    def setUp(self):
        self.obj.meshwave.live = False
        self.assertIsNone(self.obj.data.shape_keys)
        set_positions(self.obj, self.rest)
        set_positions(self.proxy, self.proxy_rest)
        self.session.last_proxy = self.proxy_rest.copy()
        self.session.last_timing = {}
        bpy.context.view_layer.update()
        activate(self.proxy)

    def test_prepare_keeps_the_faces_and_adds_a_wireframe_proxy(self):
        self.assertEqual(len(self.obj.data.polygons), self.faces)
        self.assertTrue(all(len(f.vertices) == 4 for f in self.obj.data.polygons))  # quads, not triangulated
        self.assertEqual(self.proxy.display_type, "WIRE")
        self.assertEqual(self.proxy.matrix_world, self.obj.matrix_world)
        self.assertEqual(len(self.proxy.data.vertices), self.session.proxy_count)
        np.testing.assert_allclose(self.proxy_rest, self.session.session.proxy_positions(), rtol=0, atol=1e-6)
        self.assertIs(bpy.context.view_layer.objects.active, self.proxy)

    def test_local_frames_turn_the_mesh_with_the_proxy(self):
        # The panel's Frames: "local" turns the grid's bumps with a quarter turn
        # of the whole proxy (a rigid turn of the mesh), "world" does not.
        turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
        gaps = {}
        try:
            for frames in ("local", "world"):
                self.obj.meshwave.frames = frames
                set_positions(self.proxy, self.proxy_rest @ turn.T)
                self.assertEqual(bpy.ops.meshwave.update(filter="identity"), {"FINISHED"})
                self.assertEqual(self.session.session.frames, frames)
                gaps[frames] = float(np.abs(positions(self.obj) - self.rest @ turn.T).max()) / diagonal(self.rest)
        finally:
            self.obj.meshwave.frames = "world"
        print(f"quarter turn of the proxy: {gaps['local']:.3g} x diagonal from the rigid turn in local frames, "
              f"{gaps['world']:.3g} in world frames")
        self.assertLessEqual(gaps["local"], 1e-4)
        self.assertGreater(gaps["world"], 1e-3)

    def moved_proxy(self, k=None, lift=0.2):
        p = self.proxy_rest.copy()
        k = int(np.argmin(np.linalg.norm(p[:, :2], axis=1))) if k is None else k
        p[k, 2] += lift
        return p

    def test_live_mode_edits_on_a_proxy_change_and_only_then(self):
        live = addon().live
        s = self.session
        self.obj.meshwave.live = True
        edits = s.edits
        bpy.context.view_layer.update()  # nothing changed: no depsgraph update, no edit
        self.assertEqual(s.edits, edits)
        # The object itself moves (its proxy, a child, with it): handler called, no edit.
        self.obj.location.x += 0.5
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits, "moving the object ran an edit")
        np.testing.assert_array_equal(positions(self.obj), self.rest)
        self.obj.location.x -= 0.5
        bpy.context.view_layer.update()
        # Another object changes: no edit.
        bpy.ops.object.empty_add(location=(0, 0, 5))
        bpy.context.active_object.location.z += 1
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits, "a change elsewhere ran an edit")
        # A proxy vertex moves: one edit, the one update() runs.
        moved = self.moved_proxy()
        set_positions(self.proxy, moved)
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits + 1)
        want = s.session.edit(positions(self.proxy), "smooth-deformation")
        np.testing.assert_allclose(positions(self.obj), want, rtol=0, atol=1e-6 * diagonal(self.rest))
        self.assertGreater(float(np.abs(positions(self.obj) - self.rest).max()), 0.02)
        # The handler's own write into the mesh triggered an update; it ran no edit.
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits + 1)
        # Right after an edit the throttle holds the next change back, and
        # the timer (which background Blender does not run: called here) applies it.
        s.last_timing["total"] = max(s.last_timing["total"], 0.05)
        s.last_timing["finished"] = time.perf_counter()
        set_positions(self.proxy, self.moved_proxy(lift=0.3))
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits + 1, "the throttle let an edit through")
        self.assertTrue(s.pending)
        self.assertTrue(bpy.app.timers.is_registered(live._run_pending))
        time.sleep(max(0.0, s.last_timing["finished"] + s.last_timing["total"] - time.perf_counter()) + 0.005)
        self.assertIsNone(live._run_pending())
        self.assertEqual(s.edits, edits + 2)
        self.assertFalse(s.pending)
        bpy.app.timers.unregister(live._run_pending)
        np.testing.assert_allclose(positions(self.obj), s.session.edit(positions(self.proxy), "smooth-deformation"),
                                   rtol=0, atol=1e-6 * diagonal(self.rest))
        # Live mode off: a proxy change runs nothing.
        self.obj.meshwave.live = False
        set_positions(self.proxy, self.moved_proxy(lift=0.1))
        bpy.context.view_layer.update()
        self.assertEqual(s.edits, edits + 2)

    def test_live_mode_follows_edit_mode(self):
        """In edit mode the proxy's positions come from its edit data."""
        import bmesh
        s = self.session
        self.obj.meshwave.live = True
        bpy.ops.object.mode_set(mode="EDIT")
        try:
            bm = bmesh.from_edit_mesh(self.proxy.data)
            bm.verts.ensure_lookup_table()
            bm.verts[3].co.z += 0.25
            bmesh.update_edit_mesh(self.proxy.data)
            edits = s.edits
            bpy.context.view_layer.update()
            self.assertEqual(s.edits, edits + 1)
        finally:
            bpy.ops.object.mode_set(mode="OBJECT")
        want = s.session.edit(self.moved_proxy(k=3, lift=0.25), "smooth-deformation")
        np.testing.assert_allclose(positions(self.obj), want, rtol=0, atol=1e-5 * diagonal(self.rest))

    def test_panel_filters(self):
        ui = addon().ui
        settings = self.obj.meshwave
        self.assertEqual(ui.filter_for(settings), "smooth-deformation")
        settings.filter_mode, settings.strength = "smooth-details", 3
        self.assertEqual(ui.filter_for(settings), "smooth-details=3")
        settings.filter_mode, settings.strength = "enhance-details", 1.5
        self.assertEqual(ui.filter_for(settings), "enhance-details=1.5")
        # Gains per band equal to smooth-deformation (K = 3) give its result.
        settings.filter_mode = "CUSTOM"
        settings.original_gains = (1, 1, 1, 1)
        settings.deformation_gains = (0, 0, 0, 1)
        moved = self.moved_proxy()
        set_positions(self.proxy, moved)
        self.assertEqual(bpy.ops.meshwave.update(filter=ui.filter_for(settings)), {"FINISHED"})
        want = self.session.session.edit(positions(self.proxy), "smooth-deformation")
        np.testing.assert_allclose(positions(self.obj), want, rtol=0, atol=1e-9 + 1e-6 * diagonal(self.rest))
        # Live mode takes the same gains.
        settings.live = True
        self.session.last_timing = {}  # no throttle wait after the update above
        set_positions(self.proxy, self.moved_proxy(lift=0.3))
        edits = self.session.edits
        bpy.context.view_layer.update()
        self.assertEqual(self.session.edits, edits + 1, self.session.live_error)
        self.assertEqual(self.session.live_error, "")
        want = self.session.session.edit(positions(self.proxy), "smooth-deformation")
        np.testing.assert_allclose(positions(self.obj), want, rtol=0, atol=1e-9 + 1e-6 * diagonal(self.rest))
        settings.live = False
        settings.filter_mode, settings.strength = "smooth-deformation", 0

    def test_panel_draws(self):
        """The N-panel, drawn into a layout that records what it shows (the
        real one needs a window, which background Blender lacks)."""
        ui = addon().ui

        def draw(obj):
            log = []
            activate(obj)
            ui.VIEW3D_PT_meshwave.draw(SimpleNamespace(layout=RecordingLayout(log)), bpy.context)
            return log

        bpy.ops.meshwave.update()
        log = draw(self.proxy)  # the proxy active: the panel shows its object's session
        self.assertIn(("label", "Grid"), log)
        operators = {entry[1]: entry[2] for entry in log if entry[0] == "operator"}
        self.assertEqual(set(operators), {"meshwave.prepare", "meshwave.update", "meshwave.write_morph_target"})
        self.assertEqual(operators["meshwave.update"].filter, "smooth-deformation")
        self.assertTrue(any(e[0] == "label" and e[1].startswith("last ") for e in log), log)
        for name in ("resolution", "sampling", "filter_mode", "strength", "live"):
            self.assertIn(("prop", name), log)
        self.obj.meshwave.filter_mode = "CUSTOM"
        try:
            log = draw(self.obj)
            self.assertEqual(sum(1 for e in log if e[:2] == ("prop", "deformation_gains")), engine_levels())
            update = next(e[2] for e in log if e[:2] == ("operator", "meshwave.update"))
            self.assertEqual(update.filter, ui.filter_for(self.obj.meshwave))
        finally:
            self.obj.meshwave.filter_mode = "smooth-deformation"
        bpy.ops.mesh.primitive_cube_add()
        cube = bpy.context.active_object
        try:
            self.assertEqual([e[1] for e in draw(cube) if e[0] == "operator"], ["meshwave.prepare"])
        finally:
            bpy.data.objects.remove(cube)

    def test_errors_are_reported_with_the_modules_message(self):
        meshwave = addon().engine.meshwave_module()
        with self.assertRaises(meshwave.Error) as caught:
            self.session.session.edit(self.proxy_rest, "smooth-everything")
        with self.assertRaises(RuntimeError) as reported:
            bpy.ops.meshwave.update(filter="smooth-everything")
        self.assertIn(str(caught.exception), str(reported.exception))
        with self.assertRaises(RuntimeError) as reported:
            bpy.ops.meshwave.update(filter="{not json")
        self.assertIn("filter: not valid JSON", str(reported.exception))
        # An unprepared object: update's poll fails; prepare of the proxy says what to do.
        bpy.ops.mesh.primitive_cube_add()
        cube = bpy.context.active_object
        self.assertFalse(bpy.ops.meshwave.update.poll())
        activate(self.proxy)
        with self.assertRaises(RuntimeError) as reported:
            bpy.ops.meshwave.prepare()
        self.assertIn("is the proxy of 'Grid'", str(reported.exception))
        bpy.data.objects.remove(cube)
        # The preferences' module folder must exist.
        prefs = bpy.context.preferences.addons[ADDON].preferences
        prefs.module_path = "/nonexistent/meshwave"
        try:
            with self.assertRaises(addon().engine.AddonError) as missing:
                addon().engine.meshwave_module()
            self.assertIn("'/nonexistent/meshwave' (add-on preferences) does not exist", str(missing.exception))
        finally:
            prefs.module_path = ""
        self.assertIs(addon().engine.meshwave_module(), meshwave)

    def test_a_changed_proxy_topology_is_an_error(self):
        extra = bpy.data.meshes.new("extra")
        extra.from_pydata(self.proxy_rest.tolist()[:-1], [], [])
        old = self.proxy.data
        self.proxy.data = extra
        try:
            with self.assertRaises(RuntimeError) as reported:
                bpy.ops.meshwave.update()
            self.assertIn("vertices may move but not be added or removed", str(reported.exception))
            np.testing.assert_array_equal(positions(self.obj), self.rest)
        finally:
            self.proxy.data = old
            bpy.data.meshes.remove(extra)

    def test_morph_target(self):
        self.addCleanup(self.obj.shape_key_clear)
        set_positions(self.proxy, self.moved_proxy())
        bpy.ops.meshwave.update()
        edited = positions(self.obj)
        self.assertEqual(bpy.ops.meshwave.write_morph_target(), {"FINISHED"})
        keys = self.obj.data.shape_keys.key_blocks
        self.assertEqual([k.name for k in keys], ["Basis", "meshwave"])
        np.testing.assert_array_equal(positions(self.obj), self.rest)  # the mesh is as prepared
        basis = np.array([d.co for d in keys["Basis"].data], dtype=np.float64)
        target = np.array([d.co for d in keys["meshwave"].data], dtype=np.float64)
        np.testing.assert_array_equal(basis, self.rest)
        np.testing.assert_array_equal(target, edited)
        np.testing.assert_allclose(evaluated_positions(self.obj), edited, rtol=0, atol=1e-7)
        # Updates now go into the active shape key (the mesh's coordinates would not show).
        set_positions(self.proxy, self.moved_proxy(lift=-0.2))
        bpy.ops.meshwave.update()
        np.testing.assert_array_equal(positions(self.obj), self.rest)
        lowered = np.array([d.co for d in keys["meshwave"].data], dtype=np.float64)
        self.assertGreater(float((edited[:, 2] - lowered[:, 2]).max()), 0.1)
        # Written again: the edit moves into a new key, the one the updates went to goes back to the basis.
        self.assertEqual(bpy.ops.meshwave.write_morph_target(name="second"), {"FINISHED"})
        self.assertEqual([k.name for k in keys], ["Basis", "meshwave", "second"])
        np.testing.assert_array_equal(np.array([d.co for d in keys["meshwave"].data], dtype=np.float64), self.rest)
        np.testing.assert_array_equal(np.array([d.co for d in keys["second"].data], dtype=np.float64), lowered)
        self.assertEqual(self.obj.active_shape_key.name, "second")
        np.testing.assert_allclose(evaluated_positions(self.obj), lowered, rtol=0, atol=1e-7)


class Closed(unittest.TestCase):
    """A closed mesh (a torus): the module cuts it into discs (docs/CLOSED_MESHES.md)."""

    def test_translated_proxy_translates_a_torus(self):
        bpy.ops.mesh.primitive_torus_add(location=(0, -4, 0))
        torus = bpy.context.active_object
        torus.meshwave.resolution = "64"
        torus.meshwave.sampling = "regular"
        self.assertEqual(bpy.ops.meshwave.prepare(), {"FINISHED"})
        proxy = bpy.data.objects[torus.name + ".proxy"]
        rest = positions(torus)
        offset = np.array([0.0, 0.1, 0.3])
        set_positions(proxy, positions(proxy) + offset)
        self.assertEqual(bpy.ops.meshwave.update(filter="identity"), {"FINISHED"})
        gap = float(np.abs(positions(torus) - (rest + offset)).max())
        self.assertLessEqual(gap, 1e-4 * diagonal(rest))


class SheenCloth(unittest.TestCase):
    """The real cloth (58,081 vertices, 115,200 triangles) imported by Blender's
    glTF importer, prepared once at the default resolution."""

    @classmethod
    def setUpClass(cls):
        path = shared_data("SheenCloth/SheenCloth.gltf")
        if path is None:
            raise unittest.SkipTest("needs ../shared/data/SheenCloth (the shared test data beside the checkout; "
                                    "absent in a fresh clone)")
        engine = addon().engine
        bpy.ops.import_scene.gltf(filepath=path)
        cls.obj = next(o for o in bpy.context.selected_objects if o.type == "MESH")
        faces = len(cls.obj.data.polygons)
        activate(cls.obj)
        start = time.perf_counter()
        bpy.ops.meshwave.prepare()
        print(f"SheenCloth: prepared at N = {cls.obj.meshwave.resolution} in {time.perf_counter() - start:.2f} s")
        cls.session = engine.SESSIONS[cls.obj.name]
        cls.proxy = bpy.data.objects[cls.obj.name + ".proxy"]
        cls.rest = positions(cls.obj)
        cls.proxy_rest = positions(cls.proxy)
        cls.diagonal = diagonal(cls.rest)
        assert len(cls.obj.data.polygons) == faces, "prepare changed the faces"

    def setUp(self):
        set_positions(self.obj, self.rest)
        set_positions(self.proxy, self.proxy_rest)
        self.proxy.location = (0, 0, 0)
        activate(self.proxy)

    def test_default_resolution(self):
        self.assertEqual(self.session.options["resolution"], addon().engine.DEFAULT_RESOLUTION)
        self.assertEqual(self.session.vertex_count, 58081)

    def test_translated_proxy_translates_the_mesh(self):
        offset = np.array([0.1, -0.05, 0.2]) * self.diagonal
        set_positions(self.proxy, self.proxy_rest + offset)
        self.assertEqual(bpy.ops.meshwave.update(filter="identity"), {"FINISHED"})
        gap = float(np.abs(positions(self.obj) - (self.rest + offset)).max())
        print(f"{self.id()}: max |mesh - (rest + translation)| = {gap / self.diagonal:.2g} x diagonal")
        self.assertLessEqual(gap, 1e-4 * self.diagonal)
        # Moving the proxy object instead of its vertices does the same.
        set_positions(self.proxy, self.proxy_rest)
        self.proxy.location = offset
        self.assertEqual(bpy.ops.meshwave.update(filter="identity"), {"FINISHED"})
        self.assertLessEqual(float(np.abs(positions(self.obj) - (self.rest + offset)).max()), 1e-4 * self.diagonal)

    def test_one_moved_vertex_as_the_python_module(self):
        meshwave = addon().engine.meshwave_module()
        vertices = self.rest
        triangles = addon().engine.mesh_triangles(self.obj.data)
        self.assertEqual(len(triangles), 115200)
        module_session = meshwave.EditSession(vertices, triangles, resolution=256, sampling="adaptive")
        np.testing.assert_array_equal(module_session.proxy_positions(), self.session.session.proxy_positions())
        moved = self.proxy_rest.copy()
        k = int(np.argmax(moved[:, 2]))
        moved[k] += np.array([0.02, 0.03, 0.1]) * self.diagonal
        set_positions(self.proxy, moved)
        self.assertEqual(bpy.ops.meshwave.update(), {"FINISHED"})
        got = positions(self.obj)
        want = module_session.edit(positions(self.proxy))  # the same arrays, the default filter
        gap = float(np.abs(got - want).max())
        print(f"{self.id()}: max |add-on - module| = {gap / self.diagonal:.2g} x diagonal "
              f"(the vertex moved {0.1:.2g} x diagonal; the mesh moved up to "
              f"{float(np.abs(got - vertices).max()) / self.diagonal:.2g})")
        self.assertGreater(float(np.abs(got - vertices).max()), 0.03 * self.diagonal)
        self.assertLessEqual(gap, 1e-6 * self.diagonal)

    def test_speed_of_an_update(self):
        """Median of 5 updates (each after a proxy move) at the default resolution:
        the add-on's update (the session edit, and the transfer into Blender:
        the proxy read, foreach_set, mesh.update), then what Blender adds: the
        depsgraph's evaluation of the new mesh (its normals); and the operator
        in all (called from Python it pushes no undo step). The machine is
        shared (ctest runs this test
        alone, RUN_SERIAL, but a developer's build may not): a median over the
        budget is measured again, up to three times, and every one is printed."""
        bpy.ops.meshwave.update()  # the filter's per-filter work, done once per preset
        for attempt in range(1, 4):
            figures = self.measure_updates()
            if figures["update"] <= SPEED_BUDGET_S:
                break
        self.assertLessEqual(figures["transfer"], 0.005, "the transfer into Blender should cost little next to the edit")
        self.assertLessEqual(figures["update"], SPEED_BUDGET_S,
                             f"the update took longer than the issue's 60 ms in {attempt} tries (a loaded machine?)")

    def measure_updates(self):
        s, engine = self.session, addon().engine
        updates, edits, transfers, depsgraphs, operators = [], [], [], [], []
        for i in range(5):
            set_positions(self.proxy, self.proxy_rest + [0, 0, 1e-3 * (i + 1) * self.diagonal])
            bpy.context.view_layer.update()
            t = s.update(self.obj, self.proxy, "smooth-deformation", engine.write_target(self.obj))
            start = time.perf_counter()
            bpy.context.view_layer.update()
            depsgraphs.append(time.perf_counter() - start)
            updates.append(t["total"])
            edits.append(t["edit"])
            transfers.append(t["read"] + t["write"])
        for i in range(5):
            set_positions(self.proxy, self.proxy_rest - [0, 0, 1e-3 * (i + 1) * self.diagonal])
            bpy.context.view_layer.update()
            start = time.perf_counter()
            bpy.ops.meshwave.update()
            operators.append(time.perf_counter() - start)
        figures = {name: statistics.median(xs) for name, xs in
                   (("update", updates), ("edit", edits), ("transfer", transfers), ("depsgraph", depsgraphs),
                    ("operator", operators))}
        ms = {name: f"{1e3 * value:.1f} ms" for name, value in figures.items()}
        print(f"{self.id()}: SheenCloth (58081 vertices), N = 256, median of 5 (load average "
              f"{os.getloadavg()[0]:.2f}): update {ms['update']} = session edit {ms['edit']} + transfer into "
              f"Blender {ms['transfer']}; then Blender's depsgraph evaluation {ms['depsgraph']}; bpy.ops.meshwave.update() "
              f"in all (edit, transfer, evaluation) {ms['operator']}")
        return figures


class Unregister(unittest.TestCase):
    def test_unregister_leaves_nothing_behind(self):
        import meshwave_blender.live as live
        # Enabled twice (a reload) still means one handler.
        live.register()
        names = [h.__name__ for h in bpy.app.handlers.depsgraph_update_post]
        self.assertEqual(names.count(live.HANDLER_NAME), 1)
        bpy.app.timers.register(live._run_pending, first_interval=10)  # a deferred update waiting
        addon_utils.disable(ADDON)
        for handlers in (bpy.app.handlers.depsgraph_update_post, bpy.app.handlers.load_pre):
            self.assertEqual([h for h in handlers if getattr(h, "__module__", "").startswith(ADDON)], [])
        self.assertFalse(bpy.app.timers.is_registered(live._run_pending))
        self.assertFalse(hasattr(bpy.types.Object, "meshwave"))
        self.assertFalse(hasattr(bpy.types, "VIEW3D_PT_meshwave"))
        for op in ("MESHWAVE_OT_prepare", "MESHWAVE_OT_update", "MESHWAVE_OT_write_morph_target"):
            self.assertFalse(hasattr(bpy.types, op), op)
        self.assertEqual(addon().engine.SESSIONS, {})


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    verbosity = 2 if "-v" in argv else 1
    names = [a for a in argv if not a.startswith("-")]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable(ADDON, default_set=True, handle_error=None)
    loader = unittest.TestLoader()
    classes = {c.__name__: c for c in (Grid, Closed, SheenCloth, Unregister)}  # Unregister last: it takes the add-on away
    suite = unittest.TestSuite()
    for name in names or classes:
        case, _, method = name.partition(".")
        suite.addTest(classes[case](method) if method else loader.loadTestsFromTestCase(classes[case]))
    start = time.perf_counter()
    result = unittest.TextTestRunner(verbosity=verbosity, stream=sys.stdout).run(suite)
    print(f"blender_addon_test: {time.perf_counter() - start:.1f} s")
    return 0 if result.wasSuccessful() else 1


sys.exit(main())
