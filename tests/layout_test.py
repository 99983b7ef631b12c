#!/usr/bin/env python3
"""tools/check_layout.py: the tree keeps the module graph of docs/ARCHITECTURE.md,
and a tree that breaks it is refused with the file, the line and the edge."""
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
CHECK = ROOT / "tools" / "check_layout.py"


def run(root):
    return subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True)


class Layout(unittest.TestCase):
    def test_the_tree_follows_the_module_graph(self):
        r = run(ROOT)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("layout ok", r.stdout)

    def test_an_include_against_the_graph_is_refused_with_its_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            (root / "host" / "mesh").mkdir(parents=True)
            (root / "host" / "pipeline").mkdir(parents=True)
            (root / "host" / "pipeline" / "session.h").write_text('#include "host/mesh/mesh.h"\n')
            # the mesh module may include only common: pipeline and the I/O room are above it
            (root / "host" / "mesh" / "mesh.h").write_text(
                '#pragma once\n#include "host/common/errors.h"\n#include "host/pipeline/session.h"\n'
                '#include "gltf_io/asset.h"\n')
            r = run(root)
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("host/mesh/mesh.h:3: module 'mesh' may not include 'pipeline'", r.stdout)
            self.assertIn("host/mesh/mesh.h:4: module 'mesh' may not include 'io'", r.stdout)
            self.assertIn("2 include(s) break the layout", r.stdout)

    def test_a_module_missing_from_the_graph_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            root = pathlib.Path(tmp)
            (root / "host" / "newstage").mkdir(parents=True)
            (root / "host" / "newstage" / "a.h").write_text("#pragma once\n")
            r = run(root)
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("module 'newstage' is not in the layout", r.stdout)


if __name__ == "__main__":
    unittest.main()
