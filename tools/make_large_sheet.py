#!/usr/bin/env python3
"""Write a large bumpy sheet as a binary glTF: the large-asset benchmark input.

A regular n x n grid of vertices over the unit square, lifted by 40 seeded
Gaussian bumps, two triangles per cell: n^2 vertices, 2 (n - 1)^2 triangles,
POSITION (float32) and 32-bit indices. docs/BENCHMARKS.md "Large assets" runs
`meshwave prepare` and `meshwave filter --prep` on it.

usage: make_large_sheet.py N OUT.glb [--seed S]
"""
import argparse
import json
import struct
import sys

import numpy as np


def sheet(n, seed):
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, n)
    x, y = np.meshgrid(s, s, indexing="xy")
    z = np.zeros_like(x)
    for _ in range(40):
        cx, cy = rng.uniform(0.1, 0.9, 2)
        width = rng.uniform(0.02, 0.12)
        height = rng.uniform(-0.08, 0.08)
        z += height * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2.0 * width * width))
    positions = np.stack([x, y, z], axis=-1).reshape(-1, 3).astype(np.float32)
    i = np.arange(n - 1)
    a = (i[None, :] + n * i[:, None]).reshape(-1).astype(np.uint32)
    b, c, d = a + 1, a + n, a + n + 1
    triangles = np.stack([np.stack([a, b, d], 1), np.stack([a, d, c], 1)], 1).reshape(-1, 3)
    return positions, triangles


def write_glb(path, positions, triangles):
    pos = positions.tobytes()
    idx = triangles.astype(np.uint32).tobytes()
    binary = pos + idx
    binary += b"\0" * ((4 - len(binary) % 4) % 4)
    gltf = {
        "asset": {"version": "2.0", "generator": "meshwave tools/make_large_sheet.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "sheet"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": positions.min(0).tolist(), "max": positions.max(0).tolist()},
            {"bufferView": 1, "componentType": 5125, "count": triangles.size, "type": "SCALAR"},
        ],
    }
    text = json.dumps(gltf, separators=(",", ":")).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    total = 12 + 8 + len(text) + 8 + len(binary)
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, total))
        f.write(struct.pack("<I4s", len(text), b"JSON") + text)
        f.write(struct.pack("<I4s", len(binary), b"BIN\0") + binary)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", type=int, help="vertices per side (n^2 vertices)")
    parser.add_argument("out", help="output .glb")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.n < 2 or args.n > 4096:
        sys.exit("make_large_sheet.py: N must be in 2..4096")
    positions, triangles = sheet(args.n, args.seed)
    write_glb(args.out, positions, triangles)
    print(f"{args.out}: {len(positions)} vertices, {len(triangles)} triangles")


if __name__ == "__main__":
    main()
