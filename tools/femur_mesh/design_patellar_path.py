#!/usr/bin/python3
"""Design kneesim's patellofemoral path along the trochlear groove of the
default femur cartilage mesh (generate_femur_cartilage.py).

Writes models/knee/patellar_path.csv (columns ty_m, tx_m, rz_rad) and prints a
knee-flexion table. See models/knee/PATELLAR_PATH.md.

Method:
 1. Groove curve g(phi): the sagittal profile of the cartilage surface on the
    sulcus line z = Z_GROOVE, parameterised by its outward normal angle phi
    (phi = 0 anterior, -90 deg distal). On the trochlea this IS the mesh
    surface (the trochlear offset is zero on the sulcus line); distal of the
    trochlea, where the sulcus runs into the intercondylar notch, it is the
    same smooth base profile, i.e. a bridge over the notch resting on the
    condyles' inner margins (the patella straddles the notch in deep flexion).
 2. Patella origin p(phi) = g(phi) + H * n(phi): a patellar half-thickness H
    anterior of the groove along the local normal (an exact offset curve).
 3. Tilt: the patella's posterior surface stays tangent to the groove, so
    its sagittal angle follows the groove normal: rz = phi - phi_ext (zero at
    full extension, negative = patellar flexion about -z).
 4. phi_ext is the angle where p_y = -0.366 m (the seed's full-extension
    patella position). Rows are taken every 2 mm of ty.
 5. Knee flexion -> ty for the checks: tibia rotates by -theta about the femur
    z axis through the tibia origin; ty solves |tendon| = its length at
    extension (inextensible patellar tendon, Table 2 'patlig').
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate_femur_cartilage as gfc  # noqa: E402

H = 0.011                      # patellar half-thickness (m)
Y_EXT = -0.366                 # patella origin y at full extension (m, femur frame)
Y_TOP = -0.362                 # first row: 4 mm above extension (quadriceps pull)
DY = 0.002                     # row spacing in ty (m)
THETA_MAX_DEG = 110.0          # rows cover every ty the tendon map reaches up to here
Y_MARGIN = 0.004               # ... and this much lower (m)
PAT_TENDON_P = np.array([0.0021, 0.0015, 0.0001])    # patella frame
PAT_TENDON_T = np.array([0.0282, -0.0579, 0.0057])   # tibia frame
Z_PATELLA = 0.0                # patella origin z (femur frame)


_TABLE = None


def groove_table():
    """Dense table over phi (deg): patella origin (x, y) and groove point (x, y)."""
    global _TABLE
    if _TABLE is None:
        phi = np.round(np.arange(-88.0, gfc.PHI_TOP + 1e-9, 0.01), 6)
        dy = gfc.place_offsets(gfc.plateau_frames())[3]   # same placement as the mesh
        base = gfc.base_profiles(phi, dy["medial"], dy["lateral"])
        s = gfc.side_blend(gfc.Z_GROOVE)
        gx = (1 - s) * base["med"][0] + s * base["lat"][0] + gfc.O_L[0]
        gy = (1 - s) * base["med"][1] + s * base["lat"][1] + gfc.O_L[1]
        psi = np.radians(phi)
        _TABLE = (phi, gx + H * np.cos(psi), gy + H * np.sin(psi), gx, gy)
    return _TABLE


def _circle_above_top():
    """Above the trochlea's proximal end the groove continues as the circle of
    its top curvature (same centre and radius, phi > PHI_TOP), so the path,
    its tilt and their derivatives run on smoothly; at full extension the
    patella rests proximal to the cartilage, as in a real knee."""
    t = groove_table()
    k = len(t[0]) - 1
    dphi = math.radians(t[0][k] - t[0][k - 1])
    # groove radius of curvature at the top from the last two points
    ds = math.hypot(t[3][k] - t[3][k - 1], t[4][k] - t[4][k - 1])
    R = ds / dphi
    psi = math.radians(t[0][k])
    cx, cy = t[3][k] - R * math.cos(psi), t[4][k] - R * math.sin(psi)
    return cx, cy, R


def groove_offset(phi_deg):
    """Patella origin (x, y) and groove point (x, y), femur frame, at normal angle phi."""
    t = groove_table()
    if phi_deg <= t[0][-1]:
        return tuple(np.interp(phi_deg, t[0], c) for c in t[1:])
    cx, cy, R = _circle_above_top()
    psi = math.radians(phi_deg)
    gx, gy = cx + R * math.cos(psi), cy + R * math.sin(psi)
    return gx + H * math.cos(psi), gy + H * math.sin(psi), gx, gy


def phi_of_y(y):
    """Normal angle at which the patella origin is at height y (p_y increases with phi)."""
    t = groove_table()
    assert np.all(np.diff(t[2]) > 0)
    if y <= t[2][-1]:
        return float(np.interp(y, t[2], t[0]))
    cx, cy, R = _circle_above_top()
    s = (y - cy) / (R + H)
    if s >= 1:
        raise SystemExit("patella height %.4f m is above the groove's continuation" % y)
    return math.degrees(math.asin(s))


def rotz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def tendon_length(y, tx, rz, theta):
    pat = np.array([tx, y, Z_PATELLA]) + rotz(rz) @ PAT_TENDON_P
    tib = gfc.TIBIA_ORIGIN_F + rotz(-theta) @ PAT_TENDON_T
    return float(np.linalg.norm(pat - tib))


def knee_flexion_to_y(theta, l0, phi_ext):
    """ty at which the tendon has its extension length, knee flexion theta (rad)."""
    lo, hi = -0.43, Y_TOP
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        phi = phi_of_y(mid)
        if tendon_length(mid, groove_offset(phi)[0], math.radians(phi - phi_ext), theta) > l0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def main():
    phi_ext = phi_of_y(Y_EXT)
    l0 = tendon_length(Y_EXT, groove_offset(phi_ext)[0], 0.0, 0.0)
    # lowest ty the inextensible-tendon map reaches up to THETA_MAX_DEG (it
    # bottoms out near 120 deg, see PATELLAR_PATH.md), plus Y_MARGIN for
    # tendon stretch under load
    y_low = min(knee_flexion_to_y(math.radians(t), l0, phi_ext)
                for t in np.arange(0.0, THETA_MAX_DEG + 0.1, 2.0))
    n = int(math.ceil((Y_TOP - (y_low - Y_MARGIN)) / DY - 1e-9)) + 1
    ys = [round(Y_TOP - k * DY, 6) for k in range(n)]
    assert Y_EXT in ys
    rows = []
    for y in ys:
        phi = phi_of_y(y)
        rows.append((y, float(groove_offset(phi)[0]), math.radians(phi - phi_ext)))
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "..", "..", "models", "knee", "patellar_path.csv")
    with open(out, "w") as f:
        f.write("# kneesim patellofemoral path (right knee), written by\n"
                "# tools/femur_mesh/design_patellar_path.py -- see models/knee/PATELLAR_PATH.md.\n"
                "# Generalised coordinate: ty_m = patella origin y in the femur frame (m);\n"
                "# tx_m = its x (m, anterior) and rz_rad = patella rotation about femur z\n"
                "# (rad, + = extension) prescribed as natural cubic splines through these rows.\n"
                "# Full extension: ty = %.3f, rz = 0. Rows run from %.0f mm above extension\n"
                "# down to %.0f mm below the lowest ty of 0-%.0f deg knee flexion (tendon\n"
                "# map); patellar half-thickness %.1f mm.\n"
                % (Y_EXT, 1e3 * (Y_TOP - Y_EXT), 1e3 * Y_MARGIN, THETA_MAX_DEG, 1e3 * H))
        f.write("ty_m,tx_m,rz_rad\n")
        for y, x, r in rows:
            f.write("%.4f,%.6f,%.6f\n" % (y, x, r))
    print("tendon length at extension %.4f m, phi_ext %.2f deg, %d rows, lowest ty %.4f"
          % (l0, phi_ext, len(rows), y_low))
    print("theta_deg   ty_m     tx_m    rz_deg  -rz/theta  groove contact (x, y)")
    for th in list(range(0, 135, 15)) + [130]:
        y = knee_flexion_to_y(math.radians(th), l0, phi_ext)
        phi = phi_of_y(y)
        px, _, gx, gy = groove_offset(phi)
        rz = phi - phi_ext
        print("%5d   %.4f  %.4f  %7.2f  %8s   (%.4f, %.4f)" % (
            th, y, px, rz, "%.2f" % (-rz / th) if th else "-", gx, gy))


if __name__ == "__main__":
    main()
