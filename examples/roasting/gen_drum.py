"""Writes drum.stl: a closed roasting drum for in.roasting_drum (python3 gen_drum.py).

A cylinder of radius 0.05 m about the y axis, from y = -0.02 to 0.02 (length 0.04 m),
its mantle made of 48 rectangles split into two triangles each, and two end plates of
48 triangles fanned from the axis. ASCII STL, coordinates to 10 digits.
"""
import math

R, Y0, Y1, N = 0.05, -0.02, 0.02, 48


def facet(a, b, c):
    v = "\n".join("      vertex %.10g %.10g %.10g" % p for p in (a, b, c))
    return "  facet normal 0 0 0\n    outer loop\n%s\n    endloop\n  endfacet" % v


ring = [(R * math.cos(2 * math.pi * k / N), R * math.sin(2 * math.pi * k / N)) for k in range(N)]
facets = []
for k in range(N):
    (x0, z0), (x1, z1) = ring[k], ring[(k + 1) % N]
    a, b = (x0, Y0, z0), (x1, Y0, z1)
    c, d = (x1, Y1, z1), (x0, Y1, z0)
    facets += [facet(a, b, c), facet(a, c, d)]
for y in (Y0, Y1):
    for k in range(N):
        (x0, z0), (x1, z1) = ring[k], ring[(k + 1) % N]
        facets.append(facet((0.0, y, 0.0), (x0, y, z0), (x1, y, z1)))
print("solid drum\n%s\nendsolid drum" % "\n".join(facets))
