#!/usr/bin/env python3
"""Writes the David-like arm's illustrative visual meshes (Wavefront OBJ + MTL) next to this script.

Standard library only. Geometry is in metres in each mesh's link frame (zero configuration: arm hanging
down, x forward, y to the robot's left, z up), so every URDF visual origin is the identity.
Run:  python3 meshes/david_arm/make_meshes.py
"""
import math
import os

SEGMENTS = 32  # facets around every round shape


class Mesh:
    """Triangles with per-vertex normals, outward-facing counter-clockwise winding."""

    def __init__(self):
        self.vertices, self.normals, self.triangles = [], [], []

    def vertex(self, p, n):
        length = math.sqrt(sum(c * c for c in n))
        self.vertices.append(tuple(p))
        self.normals.append(tuple(c / length for c in n))
        return len(self.vertices) - 1

    def add(self, other):
        offset = len(self.vertices)
        self.vertices += other.vertices
        self.normals += other.normals
        self.triangles += [tuple(i + offset for i in t) for t in other.triangles]
        return self


def _place(local, axis, centre):
    """Local (u, v, w) with w along `axis` -> world, by a cyclic (handedness-preserving) permutation."""
    u, v, w = local
    p = {"x": (w, u, v), "y": (v, w, u), "z": (u, v, w)}[axis]
    return tuple(c + o for c, o in zip(p, centre))


def _direction(local, axis):
    return _place(local, axis, (0.0, 0.0, 0.0))


def frustum(axis, centre, w0, w1, r0, r1):
    """Closed (tapered) cylinder along `axis` from w0 (radius r0) to w1 > w0 (radius r1), capped."""
    m = Mesh()
    slope = (r0 - r1) / (w1 - w0)
    rings = []
    for w, r in ((w0, r0), (w1, r1)):
        ring = []
        for i in range(SEGMENTS):
            t = 2.0 * math.pi * i / SEGMENTS
            c, s = math.cos(t), math.sin(t)
            ring.append(m.vertex(_place((r * c, r * s, w), axis, centre), _direction((c, s, slope), axis)))
        rings.append(ring)
    bottom, top = rings
    for i in range(SEGMENTS):
        j = (i + 1) % SEGMENTS
        m.triangles += [(bottom[i], bottom[j], top[j]), (bottom[i], top[j], top[i])]
    for w, r, sign in ((w0, r0, -1.0), (w1, r1, 1.0)):
        normal = _direction((0.0, 0.0, sign), axis)
        hub = m.vertex(_place((0.0, 0.0, w), axis, centre), normal)
        rim = [m.vertex(_place((r * math.cos(2 * math.pi * i / SEGMENTS),
                                r * math.sin(2 * math.pi * i / SEGMENTS), w), axis, centre), normal)
               for i in range(SEGMENTS)]
        for i in range(SEGMENTS):
            j = (i + 1) % SEGMENTS
            m.triangles.append((hub, rim[i], rim[j]) if sign > 0 else (hub, rim[j], rim[i]))
    return m


def capsule(axis, centre, radius, half_length, rings=16):
    """Cylinder of `half_length` either side of `centre` along `axis`, closed by hemispheres."""
    m = Mesh()
    # (polar angle, axial shift) per ring; a capsule repeats the equator, once per hemisphere
    upper = [(math.pi * k / rings, half_length) for k in range(rings // 2 + 1)]
    lower = [(math.pi * k / rings, -half_length) for k in range(rings // 2 + (half_length == 0.0), rings + 1)]
    grid = []
    for polar, shift in upper + lower:
        ring = []
        for i in range(SEGMENTS):
            t = 2.0 * math.pi * i / SEGMENTS
            n = (math.sin(polar) * math.cos(t), math.sin(polar) * math.sin(t), math.cos(polar))
            ring.append(m.vertex(_place((radius * n[0], radius * n[1], radius * n[2] + shift), axis, centre),
                                 _direction(n, axis)))
        grid.append(ring)
    bands = len(grid) - 1
    for k in range(bands):
        top, bottom = grid[k], grid[k + 1]
        for i in range(SEGMENTS):
            j = (i + 1) % SEGMENTS
            if k != bands - 1:  # the last band's bottom ring is the south pole: one triangle per facet
                m.triangles.append((bottom[i], bottom[j], top[j]))
            if k != 0:  # the first band's top ring is the north pole
                m.triangles.append((bottom[i], top[j], top[i]))
    return m


def sphere(centre, radius):
    return capsule("z", centre, radius, 0.0)


def box(centre, size):
    """Axis-aligned box with flat faces."""
    m = Mesh()
    half = [s / 2.0 for s in size]
    for axis in range(3):
        for sign in (-1.0, 1.0):
            a, b = (axis + 1) % 3, (axis + 2) % 3  # (a, b, axis) is right-handed
            normal = [0.0, 0.0, 0.0]
            normal[axis] = sign
            corners = []
            for ua, ub in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = centre[axis] + sign * half[axis]
                p[a] = centre[a] + ua * half[a]
                p[b] = centre[b] + ub * half[b]
                corners.append(m.vertex(p, normal))
            quad = corners if sign > 0 else corners[::-1]
            m.triangles += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    return m


def union(*parts):
    m = Mesh()
    for p in parts:
        m.add(p)
    return m


# name -> (mesh, material name, rgb); the URDFs use the same rgb in their <material> elements.
TORSO_MIDLINE_Y = 0.20  # shoulder centre to the body's midline (estimate: 0.40 m between shoulder centres)
PARTS = {
    "torso": (union(box((0.0, TORSO_MIDLINE_Y, -0.11), (0.20, 0.26, 0.34)),               # chest
                    frustum("z", (-0.04, TORSO_MIDLINE_Y, 0.0), -0.60, -0.28, 0.06, 0.06),   # spine, set back
                    frustum("y", (0.0, 0.0, 0.0), 0.035, 0.07, 0.05, 0.05),            # right shoulder mount
                    frustum("y", (0.0, 0.0, 0.0), 0.33, 0.365, 0.05, 0.05),            # left shoulder mount
                    sphere((0.0, 2 * TORSO_MIDLINE_Y, 0.0), 0.065),                    # left shoulder
                    frustum("z", (0.0, TORSO_MIDLINE_Y, 0.0), 0.06, 0.11, 0.05, 0.045),  # neck
                    sphere((0.0, TORSO_MIDLINE_Y, 0.20), 0.10)),                       # head
              "torso_grey", (0.30, 0.32, 0.36)),
    "shoulder_1": (frustum("y", (0.0, 0.0, 0.0), 0.0, 0.035, 0.06, 0.06),           # q1 drive, axis y
                   "drive_grey", (0.55, 0.58, 0.62)),
    "shoulder_2": (sphere((0.0, 0.0, 0.0), 0.065), "shell_white", (0.88, 0.88, 0.86)),
    "upper_arm": (union(capsule("z", (0.0, 0.0, -0.15), 0.05, 0.10),                  # 0.30 m overall
                        frustum("y", (0.0, 0.0, -0.30), -0.055, 0.055, 0.045, 0.045)),  # elbow drive, axis y
                  "shell_white", (0.88, 0.88, 0.86)),
    "forearm": (frustum("z", (0.0, 0.0, 0.0), -0.28, 0.0, 0.035, 0.045), "shell_white", (0.88, 0.88, 0.86)),
    "hand": (union(frustum("z", (0.0, 0.0, 0.0), -0.305, -0.275, 0.03, 0.03),          # wrist
                   box((0.0, 0.0, -0.36), (0.035, 0.09, 0.12)),                       # palm, centred at the TCP
                   box((0.0, 0.0, -0.455), (0.028, 0.085, 0.07)),                     # fingers
                   box((0.0, 0.058, -0.345), (0.025, 0.026, 0.06))),                  # thumb, medial side
             "glove_black", (0.18, 0.18, 0.20)),
    "hammer_handle": (frustum("y", (0.08, 0.0, 0.0), 0.0, 0.26, 0.016, 0.013), "wood", (0.62, 0.42, 0.22)),
    "hammer_metal": (union(box((0.08, 0.245, 0.0), (0.11, 0.03, 0.03)),              # head
                           box((0.0575, 0.0, 0.0), (0.065, 0.04, 0.04))),             # clamp on the wrist
                     "steel", (0.55, 0.56, 0.60)),
}


def write_obj(directory, name, mesh, material, rgb):
    with open(os.path.join(directory, name + ".mtl"), "w") as f:
        f.write("# generated by make_meshes.py\nnewmtl %s\nKa 0 0 0\nKd %.3f %.3f %.3f\nKs 0.2 0.2 0.2\nNs 30\nd 1\n"
                % ((material,) + rgb))
    with open(os.path.join(directory, name + ".obj"), "w") as f:
        f.write("# generated by make_meshes.py: illustrative shape, metres, link frame\n")
        f.write("mtllib %s.mtl\no %s\n" % (name, name))
        f.writelines("v %.6f %.6f %.6f\n" % v for v in mesh.vertices)
        f.writelines("vn %.5f %.5f %.5f\n" % n for n in mesh.normals)
        f.write("usemtl %s\n" % material)
        f.writelines("f %d//%d %d//%d %d//%d\n" % tuple(i + 1 for i in t for _ in (0, 1)) for t in mesh.triangles)


def main():
    directory = os.path.dirname(os.path.abspath(__file__))
    for name, (mesh, material, rgb) in PARTS.items():
        write_obj(directory, name, mesh, material, rgb)
        print("%-14s %5d vertices %5d triangles" % (name, len(mesh.vertices), len(mesh.triangles)))


if __name__ == "__main__":
    main()
