#!/usr/bin/env python3
"""Writes the generated surfaces docs/FILTERS.md measures, as OFF files:

  half_cylinder.off  a smooth half-cylinder (radius 1/pi, length 1) meshed from
                     a 48 x 48 grid graded toward one corner (p = 2.5): locally
                     refined, already smooth;
  rippled_saddle.off a gentle saddle z = 0.2 (x - 1/2)(y - 1/2) with ripples
                     of height 0.004 and wavelength 1/24 (193 x 193 grid).
  eared_head.off     a scan-like head: a dome with two tall thin ears, a deep
                     narrow mouth and seeded noise of 0.1 % of its size, meshed
                     as a jittered polar grid (slivers at the centre, where
                     every ring has the same 240 vertices); 19k vertices.
  wrinkled_sheet.off a gently curved sheet with eight thin wrinkles about one
                     edge wide (161 x 161 grid, vertices jittered in plane).
  graded_rim.off     a mushroom-like cap: a flat top, a rim rounded over 3 %
                     of the radius and a flat skirt, with 40 of its 70 rings
                     packed at the rim (locally refined toward a crease).
  even_rim.off       the same kind of cap meshed evenly: 40 rings 0.025 apart,
                     96 segments, the rim's step 0.03 wide.
  soft_rim.off       another: 60 rings, 120 segments, a step 0.05 wide.

usage: make_test_surfaces.py DIR
"""
import math
import os
import random
import sys


def grid(n, place):
    vertices = []
    for j in range(n):
        for i in range(n):
            vertices.append(place(i / (n - 1), j / (n - 1)))
    faces = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            faces.append((a, a + 1, a + n + 1))
            faces.append((a, a + n + 1, a + n))
    return vertices, faces


def polar(radii, segments, place, jitter=0.0, seed=1):
    """A disc: a centre vertex and one ring of `segments` vertices per radius
    (radii increasing, the last one the border), each vertex's angle moved by
    up to jitter / 2 of a segment; place(x, y) gives the vertex."""
    rnd = random.Random(seed)
    vertices = [place(0.0, 0.0)]
    for r in radii:
        for j in range(segments):
            a = 2 * math.pi * (j + jitter * (rnd.random() - 0.5)) / segments
            vertices.append(place(r * math.cos(a), r * math.sin(a)))
    faces = []
    for j in range(segments):
        faces.append((0, 1 + j, 1 + (j + 1) % segments))
    for i in range(len(radii) - 1):
        for j in range(segments):
            a = 1 + i * segments + j
            b = 1 + i * segments + (j + 1) % segments
            c, d = a + segments, b + segments
            faces.append((a, c, d))
            faces.append((a, d, b))
    return vertices, faces


def write_off(path, vertices, faces):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
        for v in vertices:
            f.write("%.17g %.17g %.17g\n" % v)
        for t in faces:
            f.write("3 %d %d %d\n" % t)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)

    def cylinder(s, t):
        x, y = s ** 2.5, t ** 2.5
        a, r = math.pi * x, 1 / math.pi
        return (r * math.cos(a), y, r * math.sin(a))

    def saddle(s, t):
        k = 2 * math.pi * 24
        return (s, t, 0.2 * (s - 0.5) * (t - 0.5) + 0.004 * math.sin(k * s) * math.sin(k * t))

    noise = random.Random(7)

    def head(x, y):
        r2 = x * x + y * y
        z = 0.6 * math.sqrt(max(0.0, 1 - 0.8 * r2))
        for ex in (-0.45, 0.45):  # ears: tall and thin
            z += 0.35 * math.exp(-((x - ex) ** 2 + (y - 0.35) ** 2) / (2 * 0.05 ** 2))
        if abs(x) < 0.3:  # the mouth: a deep narrow groove
            z -= 0.08 * math.exp(-((y + 0.4) ** 2) / (2 * 0.02 ** 2)) * math.cos(0.5 * math.pi * x / 0.3)
        return (x, y, z + 0.002 * (noise.random() - 0.5))

    wrinkles = [(random.Random(11 + k).random(), random.Random(31 + k).random(), k * 0.4) for k in range(8)]
    shift = random.Random(5)

    def wrinkled(s, t):
        s += 0.25 / 160 * (shift.random() - 0.5) if 0 < s < 1 else 0
        t += 0.25 / 160 * (shift.random() - 0.5) if 0 < t < 1 else 0
        z = 0.1 * math.sin(math.pi * s) * math.sin(math.pi * t)
        for cx, cy, a in wrinkles:  # a ridge through (cx, cy) at angle a, 1/160 wide
            d = (s - cx) * math.sin(a) - (t - cy) * math.cos(a)
            z += 0.01 * math.exp(-d * d / (2 * (1 / 160) ** 2))
        return (s, t, z)

    def rim_cap(width):
        def place(x, y):
            r = math.hypot(x, y)
            return (x, y, 0.15 * (1 - math.tanh((r - 0.8) / width)))
        return place

    cap = rim_cap(0.012)

    rim = [0.7 + 0.2 * (i + 1) / 40 for i in range(40)]
    radii = [0.7 * (i + 1) / 20 for i in range(19)] + rim + [0.9 + 0.1 * (i + 1) / 11 for i in range(11)]

    write_off(os.path.join(out, "half_cylinder.off"), *grid(48, cylinder))
    write_off(os.path.join(out, "eared_head.off"), *polar([(i + 1) / 80 for i in range(80)], 240, head, 0.6))
    write_off(os.path.join(out, "wrinkled_sheet.off"), *grid(161, wrinkled))
    write_off(os.path.join(out, "graded_rim.off"), *polar(radii, 200, cap, 0.0))
    write_off(os.path.join(out, "rippled_saddle.off"), *grid(193, saddle))
    write_off(os.path.join(out, "even_rim.off"), *polar([(i + 1) / 40 for i in range(40)], 96, rim_cap(0.03)))
    write_off(os.path.join(out, "soft_rim.off"), *polar([(i + 1) / 60 for i in range(60)], 120, rim_cap(0.05)))


if __name__ == "__main__":
    main()
