"""Writes the files of the mesh_wall case (python3 gen.py, in the case folder):

floor.stl  (mesh type 2) floor z = 0 over [0,0.04]^2 as a 4x4 grid of 0.01 squares, two
           triangles each (diagonals alternating), except square (1,1), which holds a low
           pyramid (apex (0.015,0.015,0.003)), and squares (1,3),(2,3), which hold a V groove
           along x (bottom line y = 0.035, z = -0.003, x 0.015..0.025, triangular end caps);
           plus a 45 degree slope from the floor edge x = 0.04 up to x = 0.05, z = 0.01.
sides.stl  (mesh type 1) vertical walls x = 0, y = 0, y = 0.04 (z 0..0.035, following the
           slope at x > 0.04) and x = 0.05 (z 0.01..0.035).
           Normals point into the container; coordinates are exact decimals.
data.mesh_wall  250 spheres: jittered 10x8x3 lattice (two materials, random v and omega)
                above the floor and slope, 8 "sliders" just above the floor with large
                horizontal velocities and no spin, and 2 spheres at rest just above the
                pyramid apex and the groove rim corner (0.01, 0.03, 0).
data.hooke      the same with a 10x8x2 lattice (170 spheres).
data.few        6 spheres, each on its own feature (see in.few).
"""
import random

H = 0.035


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(u, w):
    return [u[1]*w[2]-u[2]*w[1], u[2]*w[0]-u[0]*w[2], u[0]*w[1]-u[1]*w[0]]


def orient(t, d):
    """triangle t with its right-hand normal turned towards direction d"""
    n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    if sum(n[i]*d[i] for i in range(3)) < 0:
        t = (t[0], t[2], t[1])
    return t


def floor():
    g = [0.0, 0.01, 0.02, 0.03, 0.04]
    up = (0, 0, 1)
    tris = []
    for j in range(4):
        for i in range(4):
            p00 = (g[i], g[j], 0.0); p10 = (g[i+1], g[j], 0.0)
            p11 = (g[i+1], g[j+1], 0.0); p01 = (g[i], g[j+1], 0.0)
            if (i, j) == (1, 1):
                ap = (0.015, 0.015, 0.003)
                tris += [(p00, p10, ap), (p10, p11, ap), (p11, p01, ap), (p01, p00, ap)]
            elif (i, j) in ((1, 3), (2, 3)):
                continue
            elif (i + j) % 2 == 0:
                tris += [(p00, p10, p11), (p00, p11, p01)]
            else:
                tris += [(p00, p10, p01), (p10, p11, p01)]
    a0, a1, a2 = (0.01, 0.03, 0.0), (0.02, 0.03, 0.0), (0.03, 0.03, 0.0)
    c0, c1, c2 = (0.01, 0.04, 0.0), (0.02, 0.04, 0.0), (0.03, 0.04, 0.0)
    b0, b1 = (0.015, 0.035, -0.003), (0.025, 0.035, -0.003)
    tris += [(a0, a1, b0), (a1, b1, b0), (a1, a2, b1),
             (c0, b0, c1), (c1, b0, b1), (c1, b1, c2),
             (a0, b0, c0), (a2, c2, b1)]
    for k in range(4):
        q0 = (0.04, g[k], 0.0); q1 = (0.05, g[k], 0.01)
        q2 = (0.05, g[k+1], 0.01); q3 = (0.04, g[k+1], 0.0)
        tris += [(q0, q1, q2), (q0, q2, q3)]
    return [orient(t, up) for t in tris]


def sides():
    tris = []
    def quad(a, b, c, d, n):
        tris.append(orient((a, b, c), n)); tris.append(orient((a, c, d), n))
    quad((0, 0, 0), (0, 0.04, 0), (0, 0.04, H), (0, 0, H), (1, 0, 0))
    for y, n in ((0.0, (0, 1, 0)), (0.04, (0, -1, 0))):
        quad((0, y, 0), (0.04, y, 0), (0.04, y, H), (0, y, H), n)
        quad((0.04, y, 0), (0.05, y, 0.01), (0.05, y, H), (0.04, y, H), n)
    quad((0.05, 0, 0.01), (0.05, 0.04, 0.01), (0.05, 0.04, H), (0.05, 0, H), (-1, 0, 0))
    return tris


def normal(t):
    n = cross(sub(t[1], t[0]), sub(t[2], t[0]))
    l = sum(x*x for x in n) ** 0.5
    return [x / l for x in n]


def stl(name, tris):
    out = ["solid %s" % name]
    for t in tris:
        out.append("  facet normal %.10g %.10g %.10g" % tuple(normal(t)))
        out.append("    outer loop")
        for p in t:
            out.append("      vertex %.10g %.10g %.10g" % tuple(float(x) for x in p))
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid %s" % name)
    return "\n".join(out) + "\n"


def material(t):
    return (0.004, 2500) if t == 1 else (0.003, 4000)


def header(title, rows):
    return ("LIGGGHTS data file: %s\n\n%d atoms\n2 atom types\n\n"
            "-0.001 0.051 xlo xhi\n-0.001 0.041 ylo yhi\n-0.004 0.04 zlo zhi\n\nAtoms\n\n"
            % (title, len(rows)))


def bed(layers, seed):
    random.seed(seed)
    rows, vels = [], []
    for c in range(layers):
        for b in range(8):
            for a in range(10):
                t = 1 if random.random() < 0.65 else 2
                d, rho = material(t)
                x = 0.0025 + a * 0.005 + random.uniform(-2e-4, 2e-4)
                y = 0.0025 + b * 0.005 + random.uniform(-2e-4, 2e-4)
                z = max(0.0, x - 0.04) + 0.0085 + c * 0.005 + random.uniform(-2e-4, 2e-4)
                i = len(rows) + 1
                rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, z))
                v = [random.uniform(-0.2, 0.2) for _ in range(3)]
                w = [random.uniform(-10, 10) for _ in range(3)]
                vels.append("%d %.6g %.6g %.6g %.6g %.6g %.6g" % tuple([i] + v + w))
    # sliders: just above the floor, fast horizontal velocity, no spin
    sliders = [((0.005, 0.005), (0.5, 0.4)), ((0.003, 0.025), (0.8, 0.1)),
               ((0.035, 0.035), (-0.5, -0.3)), ((0.025, 0.005), (0.1, 0.7)),
               ((0.035, 0.012), (0.4, 0.05)), ((0.005, 0.035), (0.3, -0.6)),
               ((0.035, 0.025), (-0.3, 0.35)), ((0.028, 0.022), (-0.55, -0.45))]
    for k, ((x, y), (vx, vy)) in enumerate(sliders):
        t = 1 + k % 2
        d, rho = material(t)
        i = len(rows) + 1
        rows.append("%d %d %g %g %.10g %.10g %.10g" % (i, t, d, rho, x, y, d / 2 + 1e-5))
        vels.append("%d %g %g 0 0 0 0" % (i, vx, vy))
    # two small spheres at rest just above the pyramid apex and a groove rim corner
    for x, y, z in ((0.0151, 0.0149, 0.0048), (0.0098, 0.0302, 0.0025)):
        i = len(rows) + 1
        rows.append("%d 2 0.003 4000 %.10g %.10g %.10g" % (i, x, y, z))
        vels.append("%d 0 0 0 0 0 0" % i)
    return rows, vels


def few():
    # id type diameter x y z  vx vy vz  wx wy wz
    s = [
        (1, 0.004, (0.036, 0.003, 0.006), (0, 0, -0.2)),         # A: face (vertical drop)
        (2, 0.003, (0.0181, 0.0121, 0.004), (0, 0, 0)),          # B: convex ridge (apex-(0.02,0.01) edge)
        (1, 0.003, (0.0148, 0.01505, 0.0055), (0, 0, 0)),        # C: pyramid apex (corner), off centre
        (2, 0.003, (0.004, 0.028, 0.0015 + 1e-5), (0.35, -0.1, 0)),  # D: slides across coplanar edges
        (1, 0.004, (0.024, 0.0352, 0.001), (0, 0, 0)),           # E: falls into the V groove
        (2, 0.003, (0.008, 0.004, 0.0015 + 1e-5), (-0.4, -0.12, 0)),   # F: into the x = 0 wall near the corner
    ]
    rows, vels = [], []
    for i, (t, d, p, v) in enumerate(s, 1):
        rho = material(t)[1]
        rows.append("%d %d %g %g %.10g %.10g %.10g" % ((i, t, d, rho) + p))
        vels.append("%d %g %g %g 0 0 0" % ((i,) + v))
    return rows, vels


def data(title, rows, vels):
    return header(title, rows) + "\n".join(rows) + "\n\nVelocities\n\n" + "\n".join(vels) + "\n"


if __name__ == "__main__":
    open("floor.stl", "w").write(stl("floor", floor()))
    open("sides.stl", "w").write(stl("sides", sides()))
    r, v = bed(3, 2025)
    open("data.mesh_wall", "w").write(data("250 spheres falling into an STL-mesh container", r, v))
    r, v = bed(2, 2026)
    open("data.hooke", "w").write(data("170 spheres falling into an STL-mesh container", r, v))
    r, v = few()
    open("data.few", "w").write(data("6 spheres on the features of the mesh_wall container", r, v))
