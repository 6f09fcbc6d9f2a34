#!/usr/bin/env python3
"""Generate and validate the canonical caging test objects (scenes/objects/).

Recreates the test set of the thesis (chapter III, section 3.7, Figures 3.6-3.10,
Table 3.1, and the double-sided saw blade of Figure 1.3) from its descriptions
and vertex counts:

  2D (JSON "2D polygon file", one simple counter-clockwise polygon each):
      star (14), phone (22), jigsaw (20), snake (28), gun (38), maze (54),
      convex_polygon (6), saw_k{K} (4K+2, K teeth on each side)
  3D (OFF, closed outward-oriented triangle meshes of genus 0):
      hexagon (36), culled (33), crate (41), convex_polyhedron (6)

Every file is read back from disk and validated with exact integer arithmetic
(all coordinates are written with at most 6 decimals, so scaling them by 10^6
makes them integers):
  polygons: at least 3 vertices, no repeated vertex, no collinear consecutive
            vertices, simple (no two non-adjacent edges intersect or touch),
            counter-clockwise (positive area); convex_polygon also convex.
  meshes:   triangles only, indices valid, no duplicate face, every edge in
            exactly two faces with opposite orientation, vertex-manifold, one
            connected component, Euler characteristic 2 (no handles), no
            degenerate triangle, no self-intersection (exact pairwise
            triangle-triangle test, including touching and coplanar overlap of
            neighbouring triangles), positive signed volume (outward normals);
            convex_polyhedron also strictly convex.
The script exits non-zero if any check fails.

Usage:
  python3 scripts/make_objects.py                # everything, saws k = 3, 4, 6
  python3 scripts/make_objects.py --saw 5 --saw 8   # only these saws
  python3 scripts/make_objects.py --check-only   # validate existing files
  python3 scripts/make_objects.py --preview /tmp/prev   # also write SVG views

Python 3 standard library only.
"""

import argparse
import json
import math
import os
import sys
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "scenes", "objects"))
DEFAULT_SAWS = (3, 4, 6)


# ---------------------------------------------------------------------------
# number formatting
# ---------------------------------------------------------------------------

def fmt(v):
    """A decimal with at most 6 digits after the point, no trailing zeros."""
    s = "%.6f" % v
    s = s.rstrip("0").rstrip(".")
    if s in ("-0", ""):
        s = "0"
    return s


# ---------------------------------------------------------------------------
# 2D shapes (float coordinates; rounded when written)
# ---------------------------------------------------------------------------

def signed_area_f(pts):
    a = 0.0
    for i in range(len(pts)):
        x0, y0 = pts[i]
        x1, y1 = pts[(i + 1) % len(pts)]
        a += x0 * y1 - x1 * y0
    return a / 2.0


def ccw(pts):
    return pts if signed_area_f(pts) > 0 else list(reversed(pts))


def star(points=7, r_out=3.0, r_in=1.25):
    """A 7-pointed star: 7 tips + 7 pocket bottoms = 14 vertices."""
    pts = []
    for i in range(2 * points):
        r = r_out if i % 2 == 0 else r_in
        a = math.pi / 2 + i * math.pi / points
        pts.append((r * math.cos(a), r * math.sin(a)))
    return pts


def phone():
    """A telephone handset seen from the side (22 vertices).

    A handle (top) joins an ear cup (left) and a mouth cup (right); both cups
    end in toes that point at each other, so the space under the handle is a
    wide sack-like pocket whose mouth (between the toes, bottom middle) is
    only 0.7 wide."""
    right = [(0.35, 0.0), (4.2, 0.0), (4.6, 0.8), (4.2, 2.0), (3.6, 3.4),
             (2.4, 4.1)]
    top = [(0.0, 4.4)]
    left = [(-x, y) for (x, y) in reversed(right)]
    # from the left toe tip back into the pocket and along its ceiling
    pocket_left = [(-0.35, 0.5), (-2.6, 0.9), (-2.9, 2.4), (-1.5, 2.85)]
    ceiling = [(0.0, 3.0)]
    pocket_right = [(-x, y) for (x, y) in reversed(pocket_left)]
    return right + top + left + pocket_left + ceiling + pocket_right


def jigsaw():
    """A jigsaw puzzle piece (20 vertices): a 4x4 square body with dovetail
    knobs on the right and top sides and dovetail sockets on the bottom and
    left sides (4 corners + 4 vertices per knob/socket)."""
    s = 4.0
    mh, ih, dep = 0.35, 0.7, 0.9      # socket mouth/inner half-width, depth
    nh, hh, kh = 0.35, 0.75, 1.0      # knob neck/head half-width, height
    c = s / 2
    return [
        (0.0, 0.0),
        # bottom side, socket going up into the body
        (c - mh, 0.0), (c - ih, dep), (c + ih, dep), (c + mh, 0.0),
        (s, 0.0),
        # right side, knob going out (+x)
        (s, c - nh), (s + kh, c - hh), (s + kh, c + hh), (s, c + nh),
        (s, s),
        # top side, knob going out (+y)
        (c + nh, s), (c + hh, s + kh), (c - hh, s + kh), (c - nh, s),
        (0.0, s),
        # left side, socket going in (+x)
        (0.0, c + mh), (dep, c + ih), (dep, c - ih), (0.0, c - mh),
    ]


def offset_polyline(cl, half):
    """Left and right miter offsets of an open polyline (lists of points)."""
    def unit(dx, dy):
        n = math.hypot(dx, dy)
        return dx / n, dy / n

    left, right = [], []
    m = len(cl)
    for i in range(m):
        if i == 0:
            d0 = d1 = unit(cl[1][0] - cl[0][0], cl[1][1] - cl[0][1])
        elif i == m - 1:
            d0 = d1 = unit(cl[i][0] - cl[i - 1][0], cl[i][1] - cl[i - 1][1])
        else:
            d0 = unit(cl[i][0] - cl[i - 1][0], cl[i][1] - cl[i - 1][1])
            d1 = unit(cl[i + 1][0] - cl[i][0], cl[i + 1][1] - cl[i][1])
        n0 = (-d0[1], d0[0])
        n1 = (-d1[1], d1[0])
        bx, by = n0[0] + n1[0], n0[1] + n1[1]
        # miter: offset along the bisector so that the distance to both
        # offset lines is `half`
        k = half / (bx * n0[0] + by * n0[1]) if (bx or by) else half
        x, y = cl[i]
        left.append((x + bx * k, y + by * k))
        right.append((x - bx * k, y - by * k))
    return left, right


def snake():
    """A square-wave snake (28 vertices): a band of width 0.6 meandering
    through 6 vertical runs (height 4, spacing 1.6), with a wide head.

    The 5 channels between runs open alternately up and down; fingers at the
    closed ends of two channels that open in opposite directions form
    stretching cages, and the head (wider than the band) plus the corners of
    the band give squeezing cages."""
    t, s, h = 0.6, 1.6, 4.0
    cl = []
    for run in range(6):
        x = run * s
        ys = (0.0, h) if run % 2 == 0 else (h, 0.0)
        cl.append((x, ys[0]))
        cl.append((x, ys[1]))
    left, right = offset_polyline(cl, t / 2)
    hx = 5 * s                      # head at the lower end of the last run
    head = [(hx - 0.7, -0.3), (hx - 0.25, -1.2), (hx + 0.25, -1.2),
            (hx + 0.7, -0.3)]
    return right + head + list(reversed(left))


def gun():
    """A pistol facing right (38 vertices).

    Slide with front sight and a V-notched rear sight, hammer spur,
    beavertail, a grip with finger grooves, and a trigger guard that is a
    sack-like pocket (no hole): the guard's bottom bar has a 0.35 wide gap
    under the trigger, so the guard interior is a pocket whose mouth is in the
    middle of its floor."""
    return [
        (9.0, 4.0), (9.0, 5.0),                          # muzzle
        (8.7, 5.0), (8.5, 5.3), (8.3, 5.0),              # front sight
        (2.4, 5.0), (2.3, 5.3), (2.1, 5.1), (1.9, 5.3), (1.8, 5.0),  # rear
        (1.35, 5.0), (0.65, 5.5), (1.05, 4.75),              # hammer
        (0.55, 4.45), (0.75, 4.05),                      # beavertail
        (0.05, 0.0), (1.95, 0.0),                        # grip bottom
        (2.45, 1.0), (2.35, 1.5), (2.75, 2.0), (2.65, 2.5),  # finger grooves
        (3.05, 2.8),                                     # guard bar, back
        (3.85, 2.8), (3.85, 3.1), (3.3, 3.1), (3.3, 4.0),
        (3.8, 4.0), (3.95, 3.35), (4.2, 4.0),            # trigger
        (4.9, 4.0), (4.9, 3.1), (4.2, 3.1), (4.2, 2.8),  # guard, front
        (5.0, 2.8), (5.25, 3.05), (5.25, 3.7),
        (6.6, 3.7), (6.75, 4.0),                         # dust cover
    ]


def maze():
    """A 10x10 block cut by 8 corridors (width 0.8) that enter from its
    sides (54 vertices): two T-shaped sacks, a U-shaped hook, three L-shaped
    corridors and two straight ones.  One simple polygon, no holes."""
    return [
        (0.0, 0.0),
        # bottom side (walking east)
        (2.1, 0.0), (2.1, 1.4), (0.8, 1.4), (0.8, 2.2), (4.2, 2.2),
        (4.2, 1.4), (2.9, 1.4), (2.9, 0.0),                      # T-sack
        (6.6, 0.0), (6.6, 3.0), (5.2, 3.0), (5.2, 3.8), (7.4, 3.8),
        (7.4, 0.0),                                              # L
        (10.0, 0.0),
        # right side (walking north)
        (10.0, 1.0), (8.2, 1.0), (8.2, 3.6), (9.0, 3.6), (9.0, 1.8),
        (10.0, 1.8),                                             # L
        (10.0, 4.6), (6.0, 4.6), (6.0, 7.4), (6.8, 7.4), (6.8, 5.4),
        (10.0, 5.4),                                             # L
        (10.0, 10.0),
        # top side (walking west)
        (8.4, 10.0), (8.4, 8.8), (9.2, 8.8), (9.2, 8.0), (6.4, 8.0),
        (6.4, 8.8), (7.6, 8.8), (7.6, 10.0),                     # T-sack
        (4.4, 10.0), (4.4, 6.0), (1.6, 6.0), (1.6, 8.8), (2.4, 8.8),
        (2.4, 6.8), (3.6, 6.8), (3.6, 10.0),                     # U-hook
        (0.0, 10.0),
        # left side (walking south)
        (0.0, 7.8), (1.0, 7.8), (1.0, 7.0), (0.0, 7.0),          # straight
        (0.0, 4.4), (4.6, 4.4), (4.6, 3.6), (0.0, 3.6),          # straight
    ]


def convex_polygon():
    """An irregular convex hexagon."""
    return [(0.0, 0.0), (3.0, -0.5), (4.5, 1.5), (4.0, 3.5), (1.5, 4.2),
            (-0.8, 2.2)]


def saw(k, half_width=0.15, pitch=1.0, depth=None):
    """Double-sided saw blade section (Figure 1.3), k teeth on each side.

    A thin bar (width 2*half_width, length k*pitch) carries k triangular
    teeth on its right and k on its left side, aligned; 4k+2 vertices.
    Between two neighbouring teeth of one side is a V-shaped gap (k-1 per
    side, 2k-2 in all).  The teeth are long, depth = (k-1)*pitch by default:
    a finger can only leave its gap by passing the tooth tips, i.e. at a
    distance >= 2*half_width + depth from any finger in a gap on the other
    side, while two fingers at the bottoms of any left gap and any right gap
    are at most sqrt((2*half_width)^2 + ((k-2)*pitch)^2) apart.  So one
    finger in any left gap and one in any right gap always form a squeezing
    cage: (k-1)^2 distinct two-finger cages."""
    if depth is None:
        depth = (k - 1) * pitch
    w, d, p = half_width, depth, pitch
    right = [(w, 0.0)]
    for j in range(k):
        right.append((w + d, (j + 0.5) * p))          # tooth tip
        right.append((w, (j + 1) * p))                # gap bottom / end
    left = [(-x, y) for (x, y) in reversed(right)]
    return right + left


POLYGONS = [
    ("star", star, 14),
    ("phone", phone, 22),
    ("jigsaw", jigsaw, 20),
    ("snake", snake, 28),
    ("gun", gun, 38),
    ("maze", maze, 54),
    ("convex_polygon", convex_polygon, 6),
]


# ---------------------------------------------------------------------------
# 3D meshes
# ---------------------------------------------------------------------------

class MeshBuilder:
    def __init__(self):
        self.v = []
        self.f = []

    def add(self, x, y, z):
        self.v.append((x, y, z))
        return len(self.v) - 1

    def ring(self, pts2, z):
        return [self.add(x, y, z) for (x, y) in pts2]

    def _normal(self, a, b, c):
        A, B, C = self.v[a], self.v[b], self.v[c]
        u = [B[i] - A[i] for i in range(3)]
        w = [C[i] - A[i] for i in range(3)]
        return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0])

    def tri(self, a, b, c, want):
        n = self._normal(a, b, c)
        if sum(n[i] * want[i] for i in range(3)) < 0:
            b, c = c, b
        self.f.append((a, b, c))

    def quad(self, a, b, c, d, want):
        """Quad a-b-c-d (in cyclic order, either direction)."""
        self.tri(a, b, c, want)
        self.tri(a, c, d, want)

    def fan(self, centre, loop, want):
        for i in range(len(loop)):
            self.tri(centre, loop[i], loop[(i + 1) % len(loop)], want)

    def convex_cap(self, loop, want):
        for i in range(1, len(loop) - 1):
            self.tri(loop[0], loop[i], loop[i + 1], want)

    def wall(self, ring_a, ring_b, want_fn):
        """Quads between two rings with the same number of vertices;
        want_fn(i) gives the outward direction of quad i."""
        n = len(ring_a)
        for i in range(n):
            j = (i + 1) % n
            self.quad(ring_a[i], ring_a[j], ring_b[j], ring_b[i], want_fn(i))

    def annulus(self, outer, inner, uv, want):
        """Triangulate the planar ring between two nested convex loops.

        uv maps a vertex index to 2D coordinates in the plane; the loops may
        run either way.  The loops are merged like two sorted lists: at each
        step the next triangle takes the next vertex of either loop, choosing
        the shorter new diagonal among those that do not cut into the inner
        loop (the exact validation checks the result anyway)."""
        def o2(p, q, r):
            return ((q[0] - p[0]) * (r[1] - p[1]) -
                    (q[1] - p[1]) * (r[0] - p[0]))

        def ccw_loop(loop):
            a = 0.0
            for i in range(len(loop)):
                x0, y0 = uv(loop[i])
                x1, y1 = uv(loop[(i + 1) % len(loop)])
                a += x0 * y1 - x1 * y0
            return loop if a > 0 else list(reversed(loop))

        A = ccw_loop(list(outer))
        B = ccw_loop(list(inner))
        m, n = len(A), len(B)
        # start at the inner vertex nearest to A[0]
        pa = uv(A[0])
        start = min(range(n), key=lambda j: math.dist(pa, uv(B[j])))
        B = B[start:] + B[:start]

        def enters_inner(j, x):
            """Segment from inner vertex B[j] to point x cuts into the inner
            loop (x strictly inside the loop's angle at B[j])."""
            p0, p1, p2 = uv(B[(j - 1) % n]), uv(B[j % n]), uv(B[(j + 1) % n])
            return o2(p0, p1, x) > 0 and o2(p1, p2, x) > 0

        i = j = 0
        while i < m or j < n:
            ai, bj = A[i % m], B[j % n]
            opts = []
            if i < m:
                nxt = A[(i + 1) % m]
                ok = not enters_inner(j, uv(nxt))
                opts.append((not ok, math.dist(uv(bj), uv(nxt)), "A"))
            if j < n:
                nxt = B[(j + 1) % n]
                ok = (o2(uv(bj), uv(nxt), uv(ai)) < 0 and
                      not enters_inner(j + 1, uv(ai)))
                opts.append((not ok, math.dist(uv(ai), uv(nxt)), "B"))
            opts.sort()
            if opts[0][2] == "A":
                self.tri(ai, bj, A[(i + 1) % m], want)
                i += 1
            else:
                self.tri(ai, bj, B[(j + 1) % n], want)
                j += 1


def hexagon_pts(r, phase=0.0):
    return [(r * math.cos(phase + i * math.pi / 3),
             r * math.sin(phase + i * math.pi / 3)) for i in range(6)]


def radial(ring_pts, inward=False):
    """Outward direction of wall quad i between ring points i and i+1."""
    def fn(i):
        x0, y0 = ring_pts[i]
        x1, y1 = ring_pts[(i + 1) % len(ring_pts)]
        mx, my = (x0 + x1) / 2, (y0 + y1) / 2
        return (-mx, -my, 0.0) if inward else (mx, my, 0.0)
    return fn


UP, DOWN = (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)


def hexagon():
    """Extruded hexagon with a blind hexagonal hole (36 vertices).

    A thick-walled hexagonal tube (outer circumradius 2.2, hole 1.2, top at
    z = 3) stands on a wider hexagonal base plate (circumradius 3.0,
    thickness 0.4) that closes the hole: the hole is a blind pocket whose
    floor is the thin plate.  Rings: plate bottom, plate top rim, tube foot,
    tube top, hole rim, hole floor (6 vertices each)."""
    mb = MeshBuilder()
    rp, rt, rh, f, h = 3.0, 2.2, 1.2, 0.4, 3.0
    P, T, Hh = hexagon_pts(rp), hexagon_pts(rt), hexagon_pts(rh)
    plate_bot = mb.ring(P, 0.0)
    plate_top = mb.ring(P, f)
    tube_foot = mb.ring(T, f)
    tube_top = mb.ring(T, h)
    hole_top = mb.ring(Hh, h)
    hole_bot = mb.ring(Hh, f)
    mb.convex_cap(plate_bot, DOWN)
    mb.wall(plate_bot, plate_top, radial(P))
    xy = lambda i: mb.v[i][:2]
    mb.annulus(plate_top, tube_foot, xy, UP)
    mb.wall(tube_foot, tube_top, radial(T))
    mb.annulus(tube_top, hole_top, xy, UP)
    mb.wall(hole_top, hole_bot, radial(Hh, inward=True))
    mb.convex_cap(hole_bot, UP)
    return mb


def box_ring(hx, hy):
    return [(hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy)]


def octagon_ring(hx, hy, c):
    return [(hx, -hy + c), (hx, hy - c), (hx - c, hy), (-hx + c, hy),
            (-hx, hy - c), (-hx, -hy + c), (-hx + c, -hy), (hx - c, -hy)]


def culled():
    """Culled box (33 vertices): a hollow box (outer 7 x 5 x 3, walls, floor
    and top 0.5 thick) whose top side is culled away except for a rim: the
    top is a large window (4.4 x 2.4, corners chamfered) and the rim
    overhangs the cavity (6 x 4 x 2) by 0.8 on every side, so the cavity is
    a sack whose mouth is smaller than itself.  Rings: outer bottom (4) + outer top (4), window at
    top (8) and under the lid (8), cavity top (4) and floor (4), and the
    centre of the outer bottom face (1, fan apex)."""
    mb = MeshBuilder()
    ox, oy, oz = 3.5, 2.5, 3.0
    t = 0.5
    O = box_ring(ox, oy)
    I = box_ring(ox - t, oy - t)
    W = octagon_ring(2.2, 1.2, 0.4)
    ob = mb.ring(O, 0.0)
    ot = mb.ring(O, oz)
    wt = mb.ring(W, oz)
    wb = mb.ring(W, oz - t)
    ct = mb.ring(I, oz - t)
    cb = mb.ring(I, t)
    centre = mb.add(0.0, 0.0, 0.0)
    xy = lambda i: mb.v[i][:2]
    mb.fan(centre, ob, DOWN)
    mb.wall(ob, ot, radial(O))
    mb.annulus(ot, wt, xy, UP)
    mb.wall(wt, wb, radial(W, inward=True))
    mb.annulus(ct, wb, xy, DOWN)
    mb.wall(ct, cb, radial(I, inward=True))
    mb.convex_cap(cb, UP)
    return mb


def crate():
    """Crate (41 vertices): a 5 x 4 x 3.5 box with a rectangular recess
    (depth 0.6) in each of its four vertical sides.  Box corners (8) + rim
    and bottom of each recess (4 x 8) + the centre of the top face (1, fan
    apex)."""
    mb = MeshBuilder()
    hx, hy, hz = 2.5, 2.0, 3.5
    dep = 0.6
    z0, z1 = 1.0, 2.5                 # recess height range
    rx, ry = 1.5, 1.0                 # recess half-widths on the y / x faces
    bottom = mb.ring(box_ring(hx, hy), 0.0)
    top = mb.ring(box_ring(hx, hy), hz)
    # bottom/top rings run (+x,-y), (+x,+y), (-x,+y), (-x,-y)
    mb.convex_cap(bottom, DOWN)
    centre = mb.add(0.0, 0.0, hz)
    mb.fan(centre, top, UP)
    # faces: (outward normal, corner pair index in rings, in-plane axes)
    faces = [
        ((1.0, 0.0, 0.0), (0, 1)),      # +x face: corners (+x,-y),(+x,+y)
        ((0.0, 1.0, 0.0), (1, 2)),      # +y face
        ((-1.0, 0.0, 0.0), (2, 3)),     # -x face
        ((0.0, -1.0, 0.0), (3, 0)),     # -y face
    ]
    for n, (a, b) in faces:
        nx, ny, _ = n
        # in-plane horizontal axis e (unit) and the face plane offset
        e = (-ny, nx)
        half = ry if nx != 0 else rx
        plane = hx if nx != 0 else hy
        corners = [bottom[a], bottom[b], top[b], top[a]]

        def pt(s, z, depth):
            px = nx * (plane - depth) + e[0] * s
            py = ny * (plane - depth) + e[1] * s
            return (px, py, z)

        rim = [mb.add(*pt(s, z, 0.0)) for (s, z) in
               ((-half, z0), (half, z0), (half, z1), (-half, z1))]
        bot = [mb.add(*pt(s, z, dep)) for (s, z) in
               ((-half, z0), (half, z0), (half, z1), (-half, z1))]
        cz = (z0 + z1) / 2

        def uv(i, e=e, cz=cz):
            x, y, z = mb.v[i]
            return (x * e[0] + y * e[1], z - cz)

        mb.annulus(corners, rim, uv, n)
        # recess walls: outward normals point into the recess opening space
        walls_want = [(0.0, 0.0, 1.0), (-e[0], -e[1], 0.0), (0.0, 0.0, -1.0),
                      (e[0], e[1], 0.0)]
        for i in range(4):
            j = (i + 1) % 4
            mb.quad(rim[i], rim[j], bot[j], bot[i], walls_want[i])
        mb.convex_cap(bot, n)
    return mb


def convex_polyhedron():
    """A slightly irregular octahedron (6 vertices, 8 faces)."""
    mb = MeshBuilder()
    eq = [mb.add(1.5, 0.0, 0.0), mb.add(0.0, 1.0, 0.0),
          mb.add(-1.2, 0.0, 0.0), mb.add(0.0, -1.3, 0.0)]
    top = mb.add(0.2, 0.1, 1.1)
    bot = mb.add(-0.1, 0.0, -0.9)
    for i in range(4):
        a, b = eq[i], eq[(i + 1) % 4]
        mb.tri(top, a, b, UP)
        mb.tri(bot, b, a, DOWN)
    # fix orientation by the outward direction from the centroid
    cx = [sum(v[k] for v in mb.v) / len(mb.v) for k in range(3)]
    faces = []
    for (a, b, c) in mb.f:
        n = mb._normal(a, b, c)
        m = [(mb.v[a][k] + mb.v[b][k] + mb.v[c][k]) / 3 - cx[k]
             for k in range(3)]
        faces.append((a, b, c) if sum(n[k] * m[k] for k in range(3)) > 0
                     else (a, c, b))
    mb.f = faces
    return mb


MESHES = [
    ("hexagon", hexagon, 36),
    ("culled", culled, 33),
    ("crate", crate, 41),
    ("convex_polyhedron", convex_polyhedron, 6),
]


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------

def polygon_text(pts):
    body = ",".join("[%s,%s]" % (fmt(x), fmt(y)) for (x, y) in pts)
    return '{"dimension": 2, "polygons": [[%s]]}\n' % body


def off_text(mb):
    lines = ["OFF", "%d %d 0" % (len(mb.v), len(mb.f))]
    for (x, y, z) in mb.v:
        lines.append("%s %s %s" % (fmt(x), fmt(y), fmt(z)))
    for (a, b, c) in mb.f:
        lines.append("3 %d %d %d" % (a, b, c))
    return "\n".join(lines) + "\n"


def write(path, text):
    with open(path, "w", newline="\n") as fh:
        fh.write(text)


# ---------------------------------------------------------------------------
# exact validation
# ---------------------------------------------------------------------------

class Invalid(Exception):
    pass


def to_ints(values):
    """Scale exact rationals to integers by a common denominator."""
    den = 1
    for v in values:
        den = den * v.denominator // math.gcd(den, v.denominator)
    return [int(v * den) for v in values], den


def orient2(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def sgn(x):
    return (x > 0) - (x < 0)


def on_segment2(a, b, p):
    """p collinear with a-b: is it within the closed segment?"""
    return (min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and
            min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))


def segments_meet2(a, b, c, d):
    """Closed segments ab and cd intersect (or touch)?"""
    o1, o2 = sgn(orient2(a, b, c)), sgn(orient2(a, b, d))
    o3, o4 = sgn(orient2(c, d, a)), sgn(orient2(c, d, b))
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True                           # proper crossing
    if o1 == 0 and on_segment2(a, b, c):
        return True
    if o2 == 0 and on_segment2(a, b, d):
        return True
    if o3 == 0 and on_segment2(c, d, a):
        return True
    if o4 == 0 and on_segment2(c, d, b):
        return True
    return False


def read_polygon(path):
    with open(path) as fh:
        data = json.loads(fh.read(), parse_float=Fraction, parse_int=Fraction)
    if not isinstance(data, dict) or data.get("dimension") != 2:
        raise Invalid("not a 2D polygon file")
    polys = data.get("polygons")
    if not isinstance(polys, list) or len(polys) != 1:
        raise Invalid("expected exactly one polygon")
    pts = []
    for p in polys[0]:
        if len(p) != 2:
            raise Invalid("vertex with %d coordinates" % len(p))
        pts.append((Fraction(p[0]), Fraction(p[1])))
    return pts


def check_polygon(pts_q, convex=False):
    n = len(pts_q)
    if n < 3:
        raise Invalid("fewer than 3 vertices")
    flat, den = to_ints([c for p in pts_q for c in p])
    P = [(flat[2 * i], flat[2 * i + 1]) for i in range(n)]
    if len(set(P)) != n:
        raise Invalid("repeated vertex")
    for i in range(n):
        if orient2(P[i - 1], P[i], P[(i + 1) % n]) == 0:
            raise Invalid("collinear consecutive vertices at %d" % i)
    area2 = 0
    for i in range(n):
        area2 += P[i][0] * P[(i + 1) % n][1] - P[(i + 1) % n][0] * P[i][1]
    if area2 <= 0:
        raise Invalid("not counter-clockwise (signed area %s)"
                      % (Fraction(area2, 2 * den * den)))
    for i in range(n):
        a, b = P[i], P[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue                      # adjacent through vertex 0
            c, d = P[j], P[(j + 1) % n]
            if segments_meet2(a, b, c, d):
                raise Invalid("edges %d and %d intersect" % (i, j))
    reflex = sum(1 for i in range(n)
                 if orient2(P[i - 1], P[i], P[(i + 1) % n]) < 0)
    if convex and reflex:
        raise Invalid("not convex")
    return {"area": Fraction(area2, 2 * den * den), "reflex": reflex}


def read_off(path):
    with open(path) as fh:
        toks = []
        for line in fh:
            line = line.split("#", 1)[0]
            toks.extend(line.split())
    if not toks or toks[0] != "OFF":
        raise Invalid("missing OFF header")
    nv, nf = int(toks[1]), int(toks[2])
    pos = 4
    verts = []
    for _ in range(nv):
        verts.append(tuple(Fraction(t) for t in toks[pos:pos + 3]))
        pos += 3
    faces = []
    for _ in range(nf):
        k = int(toks[pos])
        if k != 3:
            raise Invalid("non-triangular face")
        faces.append(tuple(int(t) for t in toks[pos + 1:pos + 4]))
        pos += 4
    if pos != len(toks):
        raise Invalid("trailing data in OFF file")
    return verts, faces


def sub3(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross3(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])


def dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def drop_axis(n):
    """Index of the coordinate to drop when projecting a plane with normal n."""
    ax = [abs(c) for c in n]
    return ax.index(max(ax))


def proj(p, k):
    return tuple(p[i] for i in range(3) if i != k)


def point_in_tri2(a, b, c, p):
    o1, o2, o3 = sgn(orient2(a, b, p)), sgn(orient2(b, c, p)), sgn(orient2(c, a, p))
    return not ((o1 < 0 or o2 < 0 or o3 < 0) and (o1 > 0 or o2 > 0 or o3 > 0))


def seg_tri_meet(p, q, a, b, c):
    """Closed segment pq meets closed triangle abc (3D, exact ints)."""
    n = cross3(sub3(b, a), sub3(c, a))
    dp, dq = dot3(n, sub3(p, a)), dot3(n, sub3(q, a))
    if (dp > 0 and dq > 0) or (dp < 0 and dq < 0):
        return False
    if dp == 0 and dq == 0:
        k = drop_axis(n)
        A, B, C, Pp, Qq = (proj(x, k) for x in (a, b, c, p, q))
        if point_in_tri2(A, B, C, Pp) or point_in_tri2(A, B, C, Qq):
            return True
        return (segments_meet2(Pp, Qq, A, B) or segments_meet2(Pp, Qq, B, C)
                or segments_meet2(Pp, Qq, C, A))
    # intersection point X = (dp*q - dq*p) / (dp - dq), homogeneous
    w = dp - dq
    X = tuple(dp * q[i] - dq * p[i] for i in range(3))
    sw = sgn(w)
    for (u, v) in ((a, b), (b, c), (c, a)):
        e = sub3(v, u)
        rel = tuple(X[i] - w * u[i] for i in range(3))
        if sgn(dot3(cross3(e, rel), n)) * sw < 0:
            return False
    return True


def tris_meet(t1, t2):
    for i in range(3):
        if seg_tri_meet(t1[i], t1[(i + 1) % 3], *t2):
            return True
        if seg_tri_meet(t2[i], t2[(i + 1) % 3], *t1):
            return True
    return False


def shared_vertex_ok(v, others_a, others_b):
    """Triangles (v,a1,a2) and (v,b1,b2) share only v: is their intersection
    exactly {v}?"""
    a1, a2 = others_a
    b1, b2 = others_b
    ta, tb = (v, a1, a2), (v, b1, b2)
    # the edge opposite v must miss the other triangle entirely
    if seg_tri_meet(b1, b2, *ta) or seg_tri_meet(a1, a2, *tb):
        return False
    # the edges at v may meet the other triangle only in v
    for (tri, w) in ((ta, b1), (ta, b2), (tb, a1), (tb, a2)):
        _, e1, e2 = tri
        n = cross3(sub3(e1, v), sub3(e2, v))
        if dot3(n, sub3(w, v)) != 0:
            continue                       # leaves the plane at v
        k = drop_axis(n)
        V, E1, E2, W = (proj(x, k) for x in (v, e1, e2, w))
        d1 = (E1[0] - V[0], E1[1] - V[1])
        d2 = (E2[0] - V[0], E2[1] - V[1])
        dw = (W[0] - V[0], W[1] - V[1])
        s = sgn(d1[0] * d2[1] - d1[1] * d2[0])
        c1 = sgn(d1[0] * dw[1] - d1[1] * dw[0]) * s
        c2 = sgn(dw[0] * d2[1] - dw[1] * d2[0]) * s
        if c1 >= 0 and c2 >= 0:
            return False                   # enters the other triangle
    return True


def shared_edge_ok(u, v, a, b):
    """Triangles (u,v,a) and (u,v,b): not folded onto each other."""
    n = cross3(sub3(v, u), sub3(a, u))
    if dot3(n, sub3(b, u)) != 0:
        return True
    k = drop_axis(n)
    U, V, A, B = (proj(x, k) for x in (u, v, a, b))
    return sgn(orient2(U, V, A)) * sgn(orient2(U, V, B)) < 0


def check_mesh(verts_q, faces, convex=False):
    nv, nf = len(verts_q), len(faces)
    flat, den = to_ints([c for p in verts_q for c in p])
    V = [tuple(flat[3 * i:3 * i + 3]) for i in range(nv)]
    if len(set(V)) != nv:
        raise Invalid("repeated vertex position")
    for f in faces:
        if len(set(f)) != 3 or min(f) < 0 or max(f) >= nv:
            raise Invalid("bad face %r" % (f,))
    keys = set(tuple(sorted(f)) for f in faces)
    if len(keys) != nf:
        raise Invalid("duplicate face")
    used = set(i for f in faces for i in f)
    if len(used) != nv:
        raise Invalid("unreferenced vertex")
    # oriented edges: each directed edge once, its reverse once
    directed = {}
    for fi, (a, b, c) in enumerate(faces):
        for e in ((a, b), (b, c), (c, a)):
            if e in directed:
                raise Invalid("directed edge %r used twice (inconsistent "
                              "orientation or non-manifold)" % (e,))
            directed[e] = fi
    for (a, b) in directed:
        if (b, a) not in directed:
            raise Invalid("edge %r is a boundary edge" % ((a, b),))
    ne = len(directed) // 2
    # vertex manifold: the link of each vertex is a single cycle
    link = {}
    for (a, b, c) in faces:
        for (x, y, z) in ((a, b, c), (b, c, a), (c, a, b)):
            link.setdefault(x, {})
            if y in link[x]:
                raise Invalid("vertex %d is not manifold" % x)
            link[x][y] = z
    for x, nxt in link.items():
        start = next(iter(nxt))
        cur, steps = start, 0
        while True:
            cur = nxt.get(cur)
            steps += 1
            if cur is None:
                raise Invalid("vertex %d has an open link" % x)
            if cur == start:
                break
        if steps != len(nxt):
            raise Invalid("vertex %d is not manifold (link has several "
                          "cycles)" % x)
    # connectivity
    adj = {i: set() for i in range(nv)}
    for (a, b) in directed:
        adj[a].add(b)
    seen, stack = {0}, [0]
    while stack:
        x = stack.pop()
        for y in adj[x]:
            if y not in seen:
                seen.add(y)
                stack.append(y)
    if len(seen) != nv:
        raise Invalid("mesh has several components")
    chi = nv - ne + nf
    if chi != 2:
        raise Invalid("Euler characteristic %d (genus > 0)" % chi)
    # degenerate triangles
    T = [(V[a], V[b], V[c]) for (a, b, c) in faces]
    for fi, (a, b, c) in enumerate(T):
        if cross3(sub3(b, a), sub3(c, a)) == (0, 0, 0):
            raise Invalid("degenerate face %d" % fi)
    # signed volume
    vol6 = sum(dot3(a, cross3(b, c)) for (a, b, c) in T)
    if vol6 <= 0:
        raise Invalid("non-positive signed volume (inward orientation)")
    # self-intersections
    boxes = []
    for t in T:
        boxes.append(tuple((min(p[k] for p in t), max(p[k] for p in t))
                           for k in range(3)))
    for i in range(nf):
        fi = faces[i]
        for j in range(i + 1, nf):
            bi, bj = boxes[i], boxes[j]
            if any(bi[k][1] < bj[k][0] or bj[k][1] < bi[k][0]
                   for k in range(3)):
                continue
            fj = faces[j]
            common = set(fi) & set(fj)
            if not common:
                if tris_meet(T[i], T[j]):
                    raise Invalid("faces %d and %d intersect" % (i, j))
            elif len(common) == 1:
                v = common.pop()
                oa = [V[x] for x in fi if x != v]
                ob = [V[x] for x in fj if x != v]
                if not shared_vertex_ok(V[v], oa, ob):
                    raise Invalid("faces %d and %d (sharing a vertex) "
                                  "intersect" % (i, j))
            else:
                u, v = sorted(common)
                a = [x for x in fi if x not in common][0]
                b = [x for x in fj if x not in common][0]
                if not shared_edge_ok(V[u], V[v], V[a], V[b]):
                    raise Invalid("faces %d and %d fold onto each other"
                                  % (i, j))
    if convex:
        for fi, (a, b, c) in enumerate(T):
            n = cross3(sub3(b, a), sub3(c, a))
            for p in V:
                if p in (a, b, c):
                    continue
                if dot3(n, sub3(p, a)) >= 0:
                    raise Invalid("not strictly convex at face %d" % fi)
    return {"volume": Fraction(vol6, 6 * den ** 3), "edges": ne, "chi": chi}


# ---------------------------------------------------------------------------
# previews (optional, for eyeballing the 2D shapes)
# ---------------------------------------------------------------------------

def svg_preview(path, pts):
    xs = [float(p[0]) for p in pts]
    ys = [float(p[1]) for p in pts]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pad = 0.05 * max(x1 - x0, y1 - y0)
    sc = 500.0 / max(x1 - x0 + 2 * pad, y1 - y0 + 2 * pad)
    W, H = (x1 - x0 + 2 * pad) * sc, (y1 - y0 + 2 * pad) * sc
    path_d = " ".join("%s%.2f,%.2f" % ("M" if i == 0 else "L",
                                      (x - x0 + pad) * sc, (y1 + pad - y) * sc)
                      for i, (x, y) in enumerate(zip(xs, ys)))
    dots = "".join('<circle cx="%.2f" cy="%.2f" r="2.5" fill="red"/>'
                   % ((x - x0 + pad) * sc, (y1 + pad - y) * sc)
                   for x, y in zip(xs, ys))
    write(path, '<svg xmlns="http://www.w3.org/2000/svg" width="%d" '
          'height="%d"><rect width="100%%" height="100%%" fill="white"/>'
          '<path d="%s Z" fill="#9cf" stroke="black" stroke-width="1"/>%s'
          '</svg>\n' % (W, H, path_d, dots))


# ---------------------------------------------------------------------------
# main
# ---------------------------------------------------------------------------

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=DEFAULT_OUT,
                    help="output directory (default: scenes/objects)")
    ap.add_argument("--saw", type=int, action="append", metavar="K",
                    help="only write the saw with K teeth per side "
                         "(repeatable); default: all objects and k=3,4,6")
    ap.add_argument("--check-only", action="store_true",
                    help="validate the existing files, write nothing")
    ap.add_argument("--preview", metavar="DIR",
                    help="also write SVG previews of the 2D objects to DIR")
    args = ap.parse_args(argv)

    os.makedirs(args.out, exist_ok=True)
    if args.preview:
        os.makedirs(args.preview, exist_ok=True)

    jobs = []   # (name, kind, builder, expected vertex count, convex)
    if args.saw:
        for k in args.saw:
            if k < 2:
                ap.error("--saw needs K >= 2")
            jobs.append(("saw_k%d" % k, "2d", (lambda k=k: saw(k)),
                         4 * k + 2, False))
    else:
        for name, fn, nv in POLYGONS:
            jobs.append((name, "2d", fn, nv, name.startswith("convex")))
        for k in DEFAULT_SAWS:
            jobs.append(("saw_k%d" % k, "2d", (lambda k=k: saw(k)),
                         4 * k + 2, False))
        for name, fn, nv in MESHES:
            jobs.append((name, "3d", fn, nv, name.startswith("convex")))

    failures = 0
    rows = []
    for name, kind, fn, nv_expected, convex in jobs:
        path = os.path.join(args.out, name + (".json" if kind == "2d"
                                              else ".off"))
        try:
            if not args.check_only:
                if kind == "2d":
                    write(path, polygon_text(ccw(fn())))
                else:
                    write(path, off_text(fn()))
            if kind == "2d":
                pts = read_polygon(path)
                info = check_polygon(pts, convex=convex)
                nv = len(pts)
                if args.preview:
                    svg_preview(os.path.join(args.preview, name + ".svg"), pts)
                row = (name, "polygon", nv, "%d edges" % nv,
                       "%d reflex" % info["reflex"],
                       "area %.4f" % float(info["area"]))
            else:
                verts, faces = read_off(path)
                info = check_mesh(verts, faces, convex=convex)
                nv = len(verts)
                row = (name, "mesh", nv, "%d faces" % len(faces),
                       "%d edges" % info["edges"],
                       "volume %.4f" % float(info["volume"]))
            if nv != nv_expected:
                raise Invalid("%d vertices, expected %d" % (nv, nv_expected))
            rows.append(row + ("ok",))
        except (Invalid, OSError, ValueError, KeyError, IndexError,
                TypeError) as exc:
            failures += 1
            rows.append((name, kind, "-", "-", "-", "-", "FAIL: %s" % exc))

    widths = [max(len(str(r[i])) for r in rows) for i in range(7)]
    head = ("object", "kind", "V", "F/E", "E/reflex", "measure", "check")
    widths = [max(w, len(h)) for w, h in zip(widths, head)]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths))
    print(line(head).rstrip())
    for r in rows:
        print(line(r).rstrip())
    if failures:
        print("make_objects: %d object(s) failed validation" % failures,
              file=sys.stderr)
        return 1
    print("make_objects: %d objects %s in %s"
          % (len(rows), "validated" if args.check_only
             else "written and validated", os.path.relpath(args.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
