#!/usr/bin/env python3
"""Writes patient_like_cavity.ply: a synthetic, segmentation-like stomach cavity surface.

Not any patient's: a J-shaped cavity built from closed forms, with what the parametric model
lacks and a segmentation has: a centerline that leaves its plane (the antrum swings 1.6 cm
toward the front), a fundus that bulges toward the greater curvature, a sharper antral bend,
sections that are not ellipses, and smooth low-amplitude bumps (0.6 mm) of the kind a smoothed
segmentation keeps. Closed over the fundus (the cardia capped, as segmenters usually leave it),
open at the duodenum. Metres; outward normals; binary little-endian PLY.

Run: python3 data/geometries/make_patient_like.py data/geometries/patient_like_cavity.ply
"""
import math
import struct
import sys

# Centerline control points (x, z) [m] from the fundus apex down the body and round the antrum,
# and the half-widths (toward the greater curvature, across) along it, at fractions of its length.
CONTROL = [(0.000, 0.000), (0.004, -0.030), (-0.004, -0.065), (-0.014, -0.100), (-0.022, -0.135),
           (-0.016, -0.170), (0.006, -0.196), (0.036, -0.205), (0.062, -0.193), (0.078, -0.172)]
PROFILE = [  # (fraction, semi_major, semi_minor)
    (0.00, 0.000, 0.000), (0.04, 0.026, 0.026), (0.10, 0.038, 0.036), (0.22, 0.046, 0.040),
    (0.36, 0.045, 0.038), (0.50, 0.040, 0.034), (0.62, 0.031, 0.028), (0.72, 0.022, 0.021),
    (0.80, 0.016, 0.016), (0.88, 0.011, 0.011), (0.93, 0.0085, 0.0085), (1.00, 0.0100, 0.0100)]
RINGS, SEGMENTS = 170, 72


def catmull_rom(points, samples):
    out = []
    n = len(points)
    for i in range(n - 1):
        p0, p1, p2, p3 = points[max(i - 1, 0)], points[i], points[i + 1], points[min(i + 2, n - 1)]
        for k in range(samples):
            t = k / samples
            out.append(tuple(0.5 * ((2 * b) + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t * t +
                                    (-a + 3 * b - 3 * c + d) * t ** 3) for a, b, c, d in zip(p0, p1, p2, p3)))
    out.append(points[-1])
    return out


def lerp_profile(f):
    for (f0, a0, b0), (f1, a1, b1) in zip(PROFILE, PROFILE[1:]):
        if f <= f1:
            w = (f - f0) / (f1 - f0)
            # A smooth step between the tabulated sizes, so the wall has no kinks.
            w = w * w * (3 - 2 * w)
            return a0 + w * (a1 - a0), b0 + w * (b1 - b0)
    return PROFILE[-1][1], PROFILE[-1][2]


def main(path):
    # Chaikin's corner cutting (ends kept) before the spline: a curvature without spikes at the
    # control points, as a smoothed segmentation's axis has.
    control = CONTROL
    for _ in range(3):
        cut = [control[0]]
        for p, q in zip(control, control[1:]):
            cut += [tuple(0.75 * a + 0.25 * b for a, b in zip(p, q)), tuple(0.25 * a + 0.75 * b for a, b in zip(p, q))]
        control = cut + [control[-1]]
    dense = catmull_rom(control, 8)
    # 3D centerline: the antrum swings toward +y (out of the x-z plane).
    pts = []
    cum = [0.0]
    for i, (x, z) in enumerate(dense):
        pts.append((x, 0.0, z))
        if i:
            cum.append(cum[-1] + math.dist(pts[-1], pts[-2]))
    length = cum[-1]
    pts = [(x, 0.016 * math.sin(math.pi * min(1.0, max(0.0, (s / length - 0.45) / 0.55))) ** 2, z)
           for (x, _, z), s in zip(pts, cum)]

    def at(s):
        for i in range(len(cum) - 1):
            if s <= cum[i + 1]:
                w = (s - cum[i]) / (cum[i + 1] - cum[i])
                return tuple(a + w * (b - a) for a, b in zip(pts[i], pts[i + 1]))
        return pts[-1]

    def tangent(s):
        h = 1e-4 * length
        a, b = at(max(s - h, 0.0)), at(min(s + h, length))
        d = [q - p for p, q in zip(a, b)]
        n = math.sqrt(sum(c * c for c in d))
        return [c / n for c in d]

    verts, faces = [], []
    # Parallel-transported frame from the greater-curvature side at the apex (-x): it follows
    # the bend without twisting, so 'major' stays on the greater curvature round the antrum.
    major = [-1.0, 0.0, 0.0]
    f_dome = 0.10
    a_dome, b_dome = lerp_profile(f_dome)
    for r in range(1, RINGS + 1):
        u = r / RINGS
        # Rings crowd toward the apex, where the dome turns fastest: f = u (u + c) / (1 + c).
        f = u * (u + 0.5) / 1.5
        s = f * length
        c, t = at(s), tangent(s)
        dot = sum(a * b for a, b in zip(major, t))
        major = [a - dot * b for a, b in zip(major, t)]
        n = math.sqrt(sum(a * a for a in major))
        major = [a / n for a in major]
        m = major
        v = [t[1] * m[2] - t[2] * m[1], t[2] * m[0] - t[0] * m[2], t[0] * m[1] - t[1] * m[0]]
        if f < f_dome:  # the fundus dome: an ellipsoidal cap on the first tabulated section
            w = math.sqrt(max(0.0, 1 - (1 - f / f_dome) ** 2))
            a, b = a_dome * w, b_dome * w
        else:
            a, b = lerp_profile(f)
        # The fundus bulges toward the greater curvature.
        bulge = 0.006 * math.exp(-((f - 0.14) / 0.07) ** 2)
        for k in range(SEGMENTS):
            th = 2 * math.pi * k / SEGMENTS
            # Not an ellipse: a flattened lesser side and smooth bumps (a smoothed segmentation),
            # both fading where the section is small.
            squash = 1.0 - 0.08 * max(0.0, -math.cos(th)) ** 2
            fade = min(1.0, a / 0.015)
            bumps = fade * (0.0006 * math.sin(3 * th + 40 * f) * math.sin(11 * f + 1.3) +
                            0.0004 * math.cos(5 * th - 23 * f))
            ra, rb = a * squash + bumps, b + bumps
            off = bulge * (1 + math.cos(th)) / 2
            p = [c[i] + (ra * math.cos(th) + off) * m[i] + rb * math.sin(th) * v[i] for i in range(3)]
            verts.append(p)
    apex = len(verts)
    verts.append(list(at(0.0)))
    for r in range(RINGS - 1):
        for k in range(SEGMENTS):
            p, q = r * SEGMENTS + k, r * SEGMENTS + (k + 1) % SEGMENTS
            faces += [(p, p + SEGMENTS, q), (q, p + SEGMENTS, q + SEGMENTS)]
    for k in range(SEGMENTS):
        faces.append((apex, k, (k + 1) % SEGMENTS))

    # Orient outward: the signed volume of the surface closed at the duodenal end must be positive.
    def signed_volume(fs):
        vol = 0.0
        for i, j, k in fs:
            a, b, c = verts[i], verts[j], verts[k]
            vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0])) / 6
        return vol
    last = (RINGS - 1) * SEGMENTS
    centre = len(verts)
    verts.append([sum(verts[last + k][i] for k in range(SEGMENTS)) / SEGMENTS for i in range(3)])
    cap = [(centre, last + (k + 1) % SEGMENTS, last + k) for k in range(SEGMENTS)]
    if signed_volume(faces + cap) < 0:
        faces = [(i, k, j) for i, j, k in faces]
        cap = [(i, k, j) for i, j, k in cap]
    worst = 0.0
    for i in range(1, len(cum) - 1):
        h = cum[i + 1] - cum[i - 1]
        t0 = [(b - a) for a, b in zip(pts[i - 1], pts[i])]
        t1 = [(b - a) for a, b in zip(pts[i], pts[i + 1])]
        n0, n1 = math.sqrt(sum(c * c for c in t0)), math.sqrt(sum(c * c for c in t1))
        turn = math.acos(max(-1.0, min(1.0, sum(a * b for a, b in zip(t0, t1)) / (n0 * n1))))
        k = 2 * turn / h * lerp_profile(cum[i] / length)[0]
        if k > worst:
            worst, where = k, cum[i] / length
    print(f"{path}: the centerline's curvature times the half-width peaks at {worst:.2f} at {where:.2f} of its length (sections overlap at 1)",
          file=sys.stderr)
    print(f"{path}: {len(verts) - 1} vertices, {len(faces)} faces, centerline {100 * length:.1f} cm, "
          f"volume {1e3 * abs(signed_volume(faces + cap)):.3f} L", file=sys.stderr)
    verts.pop()
    with open(path + ".tmp", "wb") as out:
        out.write((f"ply\nformat binary_little_endian 1.0\ncomment gisim synthetic patient-like stomach cavity, metres\n"
                   f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n"
                   f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        for p in verts:
            out.write(struct.pack("<3f", *p))
        for f in faces:
            out.write(struct.pack("<B3i", 3, *f))
    import os
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "patient_like_cavity.ply")
