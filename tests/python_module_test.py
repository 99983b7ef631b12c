#!/usr/bin/env python3
"""Tests of the meshwave Python module (python/, docs/PYTHON.md).

CliComparison: the module's filter() and edit() against `meshwave filter` and
`meshwave edit` (an edits JSON moving the same proxy vertex) on the same
file, with the same options: the same pipeline must give the same vertices,
up to the float32 rounding of the file the CLI writes (TOLERANCE of the
bounding-box diagonal). The disc has duplicated vertices along a seam (as a
UV seam leaves them), so the raw vertex order and the welded copies are
part of the comparison.

Api: sessions from arrays against sessions from the file, positions() and
save(), and bad input: a missing file, a mesh index that does not exist, a
bad filter (each the CLI's own one-line message, the same exception type
every time), wrong array shapes, dtypes, counts and indices.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the built module and
MESHWAVE_TOOL the CLI: python_module_test.py [-v] CliComparison|Api.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import meshwave

TOOL = os.environ.get("MESHWAVE_TOOL", "meshwave")
SOURCE_DIR = os.environ.get("MESHWAVE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
# Largest difference module vs CLI, relative to the bounding-box diagonal: the
# CLI's output is float32 (relative rounding 6e-8 of a coordinate), the
# module's float64; the computation is the same.
TOLERANCE = 1e-6


def bumpy_disc(rings=12, segments=36, seed=3):
    """A unit polar disc with smooth random bumps and a ripple; vertex 0 is the centre.
    The vertices of the ray at angle 0 are duplicated and the triangles on
    one side of that ray use the copies (a seam: the same positions twice)."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-0.6, 0.6, size=(5, 2))
    widths = rng.uniform(0.15, 0.35, size=5)
    heights = rng.uniform(-0.25, 0.25, size=5)

    def height(x, y):  # the bumps, and a ripple of a few cells' wavelength: details a filter sees
        return sum(h * math.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2) / (2 * w * w))
                   for c, w, h in zip(centres, widths, heights)) + 0.02 * math.sin(23 * x) * math.cos(19 * y)

    vertices = [(0.0, 0.0, height(0.0, 0.0))]
    for r in range(1, rings + 1):
        for s in range(segments):
            a = 2 * math.pi * s / segments
            x, y = r / rings * math.cos(a), r / rings * math.sin(a)
            vertices.append((x, y, height(x, y)))

    def index(r, s):
        return 0 if r == 0 else 1 + (r - 1) * segments + s

    seam_copy = {}
    for r in range(1, rings + 1):
        seam_copy[index(r, 0)] = len(vertices)
        vertices.append(vertices[index(r, 0)])
    triangles = []
    for r in range(rings):
        for s in range(segments):
            s1 = (s + 1) % segments

            def v(rr, ss, last=(s1 == 0)):
                i = index(rr, ss)
                return seam_copy.get(i, i) if last and ss == 0 else i

            if r == 0:
                triangles.append((0, v(1, s), v(1, s1)))
            else:
                a, b, c, d = v(r, s), v(r, s1), v(r + 1, s1), v(r + 1, s)
                triangles.append((a, d, c))
                triangles.append((a, c, b))
    # float32 values, so a file holds them exactly.
    return np.array(vertices, dtype=np.float32).astype(np.float64), np.array(triangles, dtype=np.int64)


def write_two_mesh_gltf(path, vertices, triangles):
    """A .gltf with two meshes (the disc, and the disc lifted by 1), each on its own node."""
    import base64
    lifted = vertices + np.array([0.0, 0.0, 1.0])
    blobs, accessors, views = [], [], []
    for positions in (vertices, lifted):
        for data, kind, ctype, target in ((positions.astype(np.float32), "VEC3", 5126, 34962),
                                          (triangles.astype(np.uint32).ravel(), "SCALAR", 5125, 34963)):
            offset = sum(len(b) for b in blobs)
            blobs.append(data.tobytes())
            views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blobs[-1]), "target": target})
            accessor = {"bufferView": len(views) - 1, "componentType": ctype, "type": kind,
                        "count": len(data) if kind == "VEC3" else int(data.size)}
            if kind == "VEC3":
                accessor["min"] = data.min(axis=0).tolist()
                accessor["max"] = data.max(axis=0).tolist()
            accessors.append(accessor)
    blob = b"".join(blobs)
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
            "nodes": [{"mesh": 0}, {"mesh": 1}],
            "meshes": [{"name": "low", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]},
                       {"name": "high", "primitives": [{"attributes": {"POSITION": 2}, "indices": 3}]}],
            "accessors": accessors, "bufferViews": views,
            "buffers": [{"byteLength": len(blob),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}]}
    with open(path, "w") as f:
        json.dump(gltf, f)


def diagonal(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def run_tool(*args):
    r = subprocess.run([TOOL, *map(str, args), "--quiet"], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def cli_error(*args):
    """The one-line message the CLI prints for a failing command, without its
    "meshwave <command>: " prefix."""
    code, _, err = run_tool(*args)
    assert code != 0, "the CLI accepted " + " ".join(map(str, args))
    line = err.strip().splitlines()[-1]
    prefix = "meshwave " + str(args[0]) + ": "
    assert line.startswith(prefix), line
    return code, line[len(prefix):]


def validate(testcase, path):
    """The Khronos validator (tools/gltf_validate.js) finds no error in `path`."""
    node = shutil.which("node")
    testcase.assertIsNotNone(node, "node is needed for the glTF validator (tools/setup.sh)")
    r = subprocess.run([node, os.path.join(SOURCE_DIR, "tools", "gltf_validate.js"), str(path)],
                       capture_output=True, text=True)
    testcase.assertEqual(r.returncode, 0, r.stdout + r.stderr)
    testcase.assertEqual(json.loads(r.stdout)["errors"], 0, r.stdout)


class Fixture(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="meshwave_python_")
        cls.vertices, cls.triangles = bumpy_disc()
        cls.disc = os.path.join(cls.dir, "disc.glb")
        meshwave.write_mesh(cls.disc, cls.vertices, cls.triangles)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def assertClose(self, got, want, what):
        scale = diagonal(want)
        gap = float(np.abs(got - want).max())
        print(f"{self.id()}: {what}: max |module - CLI| = {gap:.3g} ({gap / scale:.3g} of the diagonal)")
        self.assertEqual(got.shape, want.shape)
        self.assertLessEqual(gap, TOLERANCE * scale, what)


class CliComparison(Fixture):
    def check_filter(self, preset, resolution, sampling, backend):
        out = self.path(f"cli_{preset}_{backend}.glb")
        code, _, err = run_tool("filter", self.disc, "--filter", preset, "--resolution", resolution,
                                "--sampling", sampling, "--backend", backend, "-o", out)
        self.assertEqual(code, 0, err)
        cli = meshwave.load(out).positions(0)

        session = meshwave.EditSession(meshwave.load(self.disc), resolution=resolution, sampling=sampling,
                                       backend=backend)
        got = session.filter(preset)
        # The filter moved the mesh far more than the tolerance (else the comparison proves little)...
        moved = float(np.abs(got - self.vertices).max())
        self.assertGreater(moved, 100 * TOLERANCE * diagonal(self.vertices), "the filter left the mesh as it was")
        # ... as the CLI did, and the seam copies moved together.
        self.assertClose(got, cli, f"filter {preset} ({backend}, N = {resolution}, {sampling})")
        copies = np.arange(len(self.vertices) - 12, len(self.vertices))
        originals = [1 + r * 36 for r in range(12)]
        np.testing.assert_array_equal(got[copies], got[originals])

        # save() writes what the CLI writes: the same positions in the file.
        mine = self.path(f"module_{preset}_{backend}.glb")
        session.save(mine, got)
        validate(self, mine)
        np.testing.assert_array_equal(meshwave.load(mine).positions(0), cli)

    def test_filter_cpu_matches_cli(self):
        self.check_filter("smooth-details=2", 128, "adaptive", "cpu")

    def test_filter_gpu_matches_cli(self):
        self.check_filter("enhance-details=2", 64, "regular", "gpu")

    def test_filter_transform_matches_cli(self):
        # filter_transform="decimated" is `--filter-transform decimated`, and
        # differs from the default (the stationary transform).
        out = self.path("cli_decimated.glb")
        code, _, err = run_tool("filter", self.disc, "--filter", "smooth-details=2", "--resolution", "64",
                                "--backend", "cpu", "--filter-transform", "decimated", "-o", out)
        self.assertEqual(code, 0, err)
        decimated = meshwave.EditSession(meshwave.load(self.disc), resolution=64, backend="cpu",
                                         filter_transform="decimated").filter("smooth-details=2")
        self.assertClose(decimated, meshwave.load(out).positions(0), "filter_transform=decimated")
        stationary = meshwave.EditSession(meshwave.load(self.disc), resolution=64,
                                          backend="cpu").filter("smooth-details=2")
        self.assertGreater(float(np.abs(stationary - decimated).max()), 100 * TOLERANCE * diagonal(self.vertices))
        with self.assertRaises(meshwave.UsageError) as raised:
            meshwave.EditSession(self.vertices, self.triangles, resolution=64, filter_transform="fourier")
        self.assertIn("stationary, decimated", str(raised.exception))

    def test_tangent_guard_matches_cli(self):
        # tangent_guard=False is `--no-tangent-guard`, and differs from the default.
        out = self.path("cli_no_tangent_guard.glb")
        code, _, err = run_tool("filter", self.disc, "--filter", "smooth-details=3", "--resolution", "64",
                                "--backend", "cpu", "--no-tangent-guard", "-o", out)
        self.assertEqual(code, 0, err)
        off = meshwave.EditSession(meshwave.load(self.disc), resolution=64, backend="cpu",
                                   tangent_guard=False).filter("smooth-details=3")
        self.assertClose(off, meshwave.load(out).positions(0), "tangent_guard=False")
        default = meshwave.EditSession(meshwave.load(self.disc), resolution=64,
                                       backend="cpu").filter("smooth-details=3")
        self.assertGreater(float(np.abs(default - off).max()), 100 * TOLERANCE * diagonal(self.vertices))

    def test_edit_matches_cli(self):
        session = meshwave.EditSession(meshwave.load(self.disc), resolution=128, backend="cpu")
        proxy = session.proxy_positions()
        self.assertEqual(proxy.shape[1], 3)
        # The proxy vertex nearest the disc's centre, lifted by a tenth of the diagonal.
        k = int(np.argmin(np.linalg.norm(proxy[:, :2], axis=1)))
        lift = 0.1 * diagonal(self.vertices)
        edits = self.path("lift.json")
        with open(edits, "w") as f:
            json.dump({"operations": [{"select": {"indices": [k]}, "translate": [0, 0, lift]}]}, f)
        out = self.path("cli_edit.glb")
        code, _, err = run_tool("edit", self.disc, "--edits", edits, "--resolution", 128, "--backend", "cpu",
                                "-o", out)
        self.assertEqual(code, 0, err)
        cli = meshwave.load(out).positions(0)

        moved = proxy.copy()
        moved[k, 2] += lift
        got = session.edit(moved)  # the default filter, as the CLI's: smooth-deformation
        self.assertGreater(float(np.abs(got - self.vertices).max()), 0.3 * lift)
        self.assertClose(got, cli, "edit (lift one proxy vertex, smooth-deformation)")
        # An unmoved proxy through the identity filter gives the mesh back.
        np.testing.assert_allclose(session.edit(proxy, "identity"), self.vertices, rtol=0, atol=1e-9)


class Api(Fixture):
    def test_arrays_session_matches_file_session(self):
        from_arrays = meshwave.EditSession(self.vertices, self.triangles, resolution=64, backend="cpu")
        from_file = meshwave.EditSession(meshwave.load(self.disc), mesh=0, resolution=64, backend="cpu")
        self.assertEqual(from_arrays.mesh, 0)
        np.testing.assert_array_equal(from_arrays.positions(), self.vertices)
        np.testing.assert_array_equal(from_file.positions(), self.vertices)
        np.testing.assert_array_equal(from_arrays.proxy_positions(), from_file.proxy_positions())
        self.assertEqual(from_arrays.proxy_triangles().shape[1], 3)
        a = from_arrays.filter("smooth-details=2")
        np.testing.assert_array_equal(a, from_file.filter("smooth-details=2"))
        # Lists and float32 convert; the same filter twice gives the same answer.
        c = meshwave.EditSession(self.vertices.astype(np.float32).astype(np.float64).tolist(),
                                 self.triangles.tolist(), resolution=64, backend="cpu")
        self.assertEqual(c.positions().shape, self.vertices.shape)
        np.testing.assert_array_equal(from_arrays.filter("smooth-details=2"), a)
        # An array session saves its vertices in their order.
        out = self.path("arrays.off")
        from_arrays.save(out, a)
        np.testing.assert_allclose(meshwave.load(out).positions(0), a, rtol=0, atol=1e-6)

    def test_local_frames_turn_the_mesh_with_the_proxy(self):
        # frames="local": the whole proxy turned a quarter about x gives the
        # mesh turned rigidly (the default world frames do not turn its bumps).
        turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
        errors = {}
        for frames in ("local", "world"):
            session = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                           backend="cpu", frames=frames)
            out = session.edit(session.proxy_positions() @ turn.T, filter="identity")
            errors[frames] = np.abs(out - self.vertices @ turn.T).max() / diagonal(self.vertices)
        self.assertLess(errors["local"], 1e-9)
        self.assertGreater(errors["world"], 1e-3)
        # The frames of a prepared session can change between edits.
        session = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                       backend="cpu")
        self.assertEqual(session.frames, "world")
        session.frames = "local"
        self.assertEqual(session.frames, "local")
        out = session.edit(session.proxy_positions() @ turn.T, filter="identity")
        self.assertLess(np.abs(out - self.vertices @ turn.T).max() / diagonal(self.vertices), 1e-9)
        with self.assertRaises(meshwave.UsageError):
            session.frames = "tangent"
        with self.assertRaises(meshwave.UsageError) as raised:
            meshwave.EditSession(self.vertices, self.triangles, resolution=64, frames="tangent")
        self.assertIn("world, local", str(raised.exception))

    def test_a_filter_file_is_read_again_when_it_changes(self):
        # The per-filter work is kept while a filter file's content stays the
        # same, and redone when the file changes under the same path.
        path = self.path("gains.json")
        session = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                       backend="cpu")
        with open(path, "w") as f:
            f.write('{"original": [{"gain": 2, "levels": 1, "bands": "details"}]}')
        first = session.filter(path)
        np.testing.assert_array_equal(session.filter(path), first)
        with open(path, "w") as f:
            f.write('{"original": [{"gain": 0, "levels": 1, "bands": "details"}]}')
        second = session.filter(path)
        self.assertGreater(np.abs(second - first).max(), 1e-6)
        fresh = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                     backend="cpu")
        np.testing.assert_array_equal(second, fresh.filter(path))

    def test_save_moves_welded_copies_by_their_mean(self):
        session = meshwave.EditSession(meshwave.load(self.disc), resolution=64, sampling="regular", backend="cpu")
        positions = session.positions()
        copy, original = len(self.vertices) - 12 + 4, 1 + 4 * 36  # a seam copy and its original
        positions[copy, 2] += 0.01  # only one of the two copies moved
        out = self.path("mean.glb")
        session.save(out, positions)
        written = meshwave.load(out).positions(0)
        want = np.float32(self.vertices[original, 2] + 0.005)
        self.assertEqual(written[copy, 2], want)
        self.assertEqual(written[original, 2], want)
        others = np.ones(len(written), dtype=bool)
        others[[copy, original]] = False
        np.testing.assert_array_equal(written[others], self.vertices[others])

    def test_asset(self):
        asset = meshwave.load(self.disc)
        self.assertEqual(len(asset.meshes), 1)
        self.assertEqual(asset.meshes[0].vertices, len(self.vertices))
        self.assertEqual(asset.meshes[0].welded_vertices, len(self.vertices) - 12)
        self.assertEqual(asset.meshes[0].triangles, len(self.triangles))
        self.assertTrue(str(asset.path).endswith("disc.glb"))
        self.assertTrue(meshwave.__version__)

    def assertRaisesMessage(self, kind, message, call, *args, **kwargs):
        with self.assertRaises(kind) as caught:
            call(*args, **kwargs)
        self.assertIsInstance(caught.exception, meshwave.Error)
        self.assertEqual(str(caught.exception), message)
        return caught.exception

    def test_missing_file_as_the_cli(self):
        missing = self.path("no_such.glb")
        code, message = cli_error("filter", missing, "--filter", "identity", "-o", self.path("x.glb"))
        self.assertEqual(code, 1)
        e = self.assertRaisesMessage(meshwave.IoError, message, meshwave.load, missing)
        self.assertIsInstance(e, OSError)

    def test_mesh_index_as_the_cli(self):
        code, message = cli_error("filter", self.disc, "--filter", "identity", "--mesh", 3,
                                  "-o", self.path("x.glb"))
        self.assertEqual(code, 1)
        e = self.assertRaisesMessage(meshwave.InputError, message, meshwave.EditSession,
                                     meshwave.load(self.disc), mesh=3)
        self.assertIsInstance(e, ValueError)
        self.assertRaisesMessage(meshwave.InputError, message, meshwave.load(self.disc).positions, 3)

    def test_several_meshes(self):
        path = self.path("two.gltf")
        write_two_mesh_gltf(path, self.vertices, self.triangles)
        asset = meshwave.load(path)
        self.assertEqual([m.name for m in asset.meshes], ["low", "high"])
        self.assertRaisesMessage(meshwave.UsageError,
                                 f'{path}: 2 meshes have triangles (0 "low", 1 "high"); pick one with a mesh index',
                                 meshwave.EditSession, asset)
        # Mesh 1 is edited; save() keeps mesh 0 as it was (the CLI's --mesh 1).
        session = meshwave.EditSession(asset, mesh=1, resolution=64, sampling="regular", backend="cpu")
        self.assertEqual(session.mesh, 1)
        got = session.filter("smooth-details=2")
        out = self.path("two_out.glb")
        session.save(out, got)
        validate(self, out)
        written = meshwave.load(out)
        np.testing.assert_array_equal(written.positions(0), self.vertices)
        np.testing.assert_array_equal(written.positions(1), got.astype(np.float32).astype(np.float64))
        cli = self.path("two_cli.glb")
        code, _, err = run_tool("filter", path, "--mesh", 1, "--filter", "smooth-details=2", "--resolution", 64,
                                "--sampling", "regular", "--backend", "cpu", "-o", cli)
        self.assertEqual(code, 0, err)
        np.testing.assert_array_equal(written.positions(1), meshwave.load(cli).positions(1))

    def test_gil_is_released_while_preparing(self):
        """Another Python thread runs while a session prepares: the longest
        pause between its steps is well below the preparation's time."""
        import threading
        import time
        done = threading.Event()
        took = []

        def prepare():
            start = time.perf_counter()
            meshwave.EditSession(self.vertices, self.triangles, resolution=256, backend="cpu")
            took.append(time.perf_counter() - start)
            done.set()

        thread = threading.Thread(target=prepare)
        last = time.perf_counter()
        longest = 0.0
        thread.start()
        while not done.is_set():
            now = time.perf_counter()
            longest = max(longest, now - last)
            last = now
            time.sleep(0.001)
        thread.join()
        print(f"{self.id()}: preparing took {took[0]:.3f} s, the other thread paused at most {longest:.3f} s")
        self.assertLess(longest, 0.5 * took[0])

    def test_bad_filter_as_the_cli(self):
        code, message = cli_error("filter", self.disc, "--filter", "smooth-everything", "-o", self.path("x.glb"))
        session = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                       backend="cpu")
        with self.assertRaises(meshwave.Error) as caught:
            session.filter("smooth-everything")
        self.assertEqual(str(caught.exception), message)
        # The session still works after the error.
        self.assertEqual(session.filter("identity").shape, self.vertices.shape)

    def test_bad_arrays(self):
        v, t = self.vertices, self.triangles
        n = len(v)
        self.assertRaisesMessage(meshwave.InputError,
                                 f"vertices: expected an array of shape (n, 3), got shape ({n}, 2)",
                                 meshwave.EditSession, v[:, :2], t)
        self.assertRaisesMessage(meshwave.InputError, "vertices: expected an array of shape (n, 3), got shape (3,)",
                                 meshwave.EditSession, [1.0, 2.0, 3.0], t)
        self.assertRaisesMessage(meshwave.InputError,
                                 "triangles: expected an array of shape (f, 3), got shape (2, 4)",
                                 meshwave.EditSession, v, [[0, 1, 2, 3], [1, 2, 3, 4]])
        self.assertRaisesMessage(meshwave.InputError, "triangles: expected integer vertex indices, got dtype float64",
                                 meshwave.EditSession, v, t.astype(np.float64))
        bad = t.copy()
        bad[5, 1] = n + 7
        self.assertRaisesMessage(meshwave.InputError,
                                 f"triangles[5] references vertex {n + 7}, but there are {n} vertices",
                                 meshwave.EditSession, v, bad)
        bad[5, 1] = -1
        self.assertRaisesMessage(meshwave.InputError, "triangles[5] has vertex index -1 (expected 0 .. 2^32 - 1)",
                                 meshwave.EditSession, v, bad)
        nan = v.copy()
        nan[4, 2] = np.nan
        self.assertRaisesMessage(meshwave.InputError, "vertices[4] is not finite (NaN or Inf)",
                                 meshwave.EditSession, nan, t)
        self.assertRaisesMessage(meshwave.UsageError, "resolution 100: expected a power of two in 64..4096",
                                 meshwave.EditSession, v, t, resolution=100)
        self.assertRaisesMessage(meshwave.UsageError, "unknown backend 'tpu' (choices: gpu, cpu)",
                                 meshwave.EditSession, v, t, backend="tpu")

    def test_bad_session_arguments(self):
        session = meshwave.EditSession(self.vertices, self.triangles, resolution=64, sampling="regular",
                                       backend="cpu")
        proxy = session.proxy_positions()
        m = len(proxy)
        self.assertRaisesMessage(meshwave.InputError,
                                 f"proxy_positions: {m - 1} positions for the {m} vertices of the proxy",
                                 session.edit, proxy[:-1])
        self.assertRaisesMessage(meshwave.InputError,
                                 f"proxy_positions: expected an array of shape (n, 3), got shape ({m}, 2)",
                                 session.edit, proxy[:, :2])
        inf = proxy.copy()
        inf[2, 0] = np.inf
        self.assertRaisesMessage(meshwave.InputError, "proxy_positions[2] is not finite (NaN or Inf)",
                                 session.edit, inf)
        n = len(self.vertices)
        self.assertRaisesMessage(meshwave.InputError, f"positions: {n - 3} positions for the {n} vertices of arrays",
                                 session.save, self.path("y.glb"), self.vertices[:-3])
        with self.assertRaises(meshwave.UsageError):
            session.save(self.path("y.stl"), self.vertices)
        self.assertFalse(os.path.exists(self.path("y.stl")))


if __name__ == "__main__":
    unittest.main()
