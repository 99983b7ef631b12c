#!/usr/bin/env python3
"""Writes the generated surfaces docs/FILTERS.md measures, as OFF files:

  half_cylinder.off  a smooth half-cylinder (radius 1/pi, length 1) meshed from
                     a 48 x 48 grid graded toward one corner (p = 2.5): locally
                     refined, already smooth;
  rippled_saddle.off a gentle saddle z = 0.2 (x - 1/2)(y - 1/2) with ripples
                     of height 0.004 and wavelength 1/24 (193 x 193 grid).

usage: make_test_surfaces.py DIR
"""
import math
import os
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

    write_off(os.path.join(out, "half_cylinder.off"), *grid(48, cylinder))
    write_off(os.path.join(out, "rippled_saddle.off"), *grid(193, saddle))


if __name__ == "__main__":
    main()
