"""Writes the STL files of the mesh_surface case (python3 gen.py, in the case folder):
box.stl (ASCII, the 12 triangles of the unit cube [0,1]^3, outward normals), cyl.bin.stl
(binary, an open cylinder of 16 facets x 2 triangles, radius 0.3, z from 0 to 0.5; float
coordinates) and square.stl (ASCII, the two triangles of the cube's z = 0 face)."""
import math, struct, sys

def box():
    v = lambda x, y, z: (float(x), float(y), float(z))
    tris = []
    # each face as two triangles, counter-clockwise seen from outside
    faces = [
        ((0,0,0),(0,1,0),(1,1,0),(1,0,0)),  # z=0, normal -z
        ((0,0,1),(1,0,1),(1,1,1),(0,1,1)),  # z=1
        ((0,0,0),(1,0,0),(1,0,1),(0,0,1)),  # y=0
        ((0,1,0),(0,1,1),(1,1,1),(1,1,0)),  # y=1
        ((0,0,0),(0,0,1),(0,1,1),(0,1,0)),  # x=0
        ((1,0,0),(1,1,0),(1,1,1),(1,0,1)),  # x=1
    ]
    for a, b, c, d in faces:
        tris.append((v(*a), v(*b), v(*c)))
        tris.append((v(*a), v(*c), v(*d)))
    return tris

def cyl(n=16, r=0.3, h=0.5):
    tris = []
    for k in range(n):
        a0, a1 = 2*math.pi*k/n, 2*math.pi*(k+1)/n
        p0 = (r*math.cos(a0), r*math.sin(a0), 0.0)
        p1 = (r*math.cos(a1), r*math.sin(a1), 0.0)
        q0 = (p0[0], p0[1], h)
        q1 = (p1[0], p1[1], h)
        tris.append((p0, p1, q1))
        tris.append((p0, q1, q0))
    return tris

def normal(t):
    a, b, c = t
    u = [b[i]-a[i] for i in range(3)]
    w = [c[i]-a[i] for i in range(3)]
    n = [u[1]*w[2]-u[2]*w[1], u[2]*w[0]-u[0]*w[2], u[0]*w[1]-u[1]*w[0]]
    l = math.sqrt(sum(x*x for x in n))
    return [x/l for x in n]

def ascii(name, tris):
    out = ["solid %s" % name]
    for t in tris:
        out.append("  facet normal %.17g %.17g %.17g" % tuple(normal(t)))
        out.append("    outer loop")
        for p in t:
            out.append("      vertex %.17g %.17g %.17g" % p)
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid %s" % name)
    return "\n".join(out) + "\n"

def binary(tris):
    b = bytearray(b"granroast mesh_surface test cylinder".ljust(80, b" "))
    b += struct.pack("<I", len(tris))
    for t in tris:
        b += struct.pack("<3f", *normal(t))
        for p in t:
            b += struct.pack("<3f", *p)
        b += struct.pack("<H", 0)
    return bytes(b)

if __name__ == "__main__":
    open("box.stl", "w").write(ascii("box", box()))
    open("cyl.bin.stl", "wb").write(binary(cyl()))
    open("square.stl", "w").write(ascii("square", box()[:2]))
