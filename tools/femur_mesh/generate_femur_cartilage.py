#!/usr/bin/python3
"""Generate kneesim's default femoral cartilage surface (right knee).

Writes, deterministically:
  models/knee/femur_cartilage.stl        binary STL, metres, femur frame
  models/knee/femur_cartilage_dims.json  measured dimensions of that mesh
  models/knee/plateaus.toml              the two tibial plateau planes and the
                                         two (optional) tibial eminence faces

Design (see models/knee/FEMUR_MESH.md): the articular surface is an open sheet
S(phi, z). For every medio-lateral station z a convex sagittal profile is
integrated from its radius of curvature R(phi) as a function of the outward
normal angle phi (phi = 0 anterior, -90 deg distal, -180 deg posterior): a
"J-curve" with a large distal (extension-facet) radius and a smaller posterior
(flexion-facet) radius. Coronal convexity of the condyles and the trochlear
groove are offsets along the profile normal. The sheet is one structured grid
(rows = phi, columns = z); the intercondylar notch is the block of cells
between the two notch edges for phi below PHI_NOTCH, left out.

Usage: generate_femur_cartilage.py [--out-dir DIR]   (default: <repo>/models/knee)
"""
import argparse
import json
import math
import os
import struct

import numpy as np

# ---------------------------------------------------------------- frames ---
# Plateau height in the tibia frame. The tibia origin sits "at the midpoint of
# the femoral condyles" (seed Chapter 3), i.e. inside them, not on their distal
# surface: the seed's own data put the joint surfaces about 20 mm below it (the
# ACL tibial insertions at y_T = -0.0215, the PCL, PFL and capsule femoral
# attachments down to femur y = -0.413, the vastii wrap cylinder of radius
# 0.025 centred at femur y = -0.403). So the plateaus are at y_T = -0.020 and
# the distal condyles touch them there (femur y = -0.424 at full extension).
PLATEAU_Y_T = -0.020
# Local design frame L: femur-frame axes, origin at the knee centre
# O_L = (-0.009, -0.401, -0.001) m in the femur frame: 23 mm above the distal
# condyles, in the tibia-origin sagittal plane (tibia origin at z = -0.001).
#
# AP placement (O_L x = -0.009, i.e. the whole sheet 9 mm posterior of the
# first design at x = 0; shape unchanged). The sheet's shape matches the Lenhart
# 2015 MRI cartilage (posterior condyles: circles of r = 19.8 mm whose centres
# lie 23-24 mm above the distal surface in both meshes), but nothing in the seed
# fixes where the condyles sit relative to its Table 2 attachments. What does:
#  - the flexion (posterior-condyle) axis passes through the epicondyles
#    (Churchill 1998, Hollister 1993), and the LCL's femoral attachment lies
#    3.1 mm posterior and 1.4 mm proximal of the lateral epicondyle (LaPrade
#    2003, the seed's source for the posterolateral corner). Table 2 puts the
#    LCL at x = -0.0157, so the lateral posterior-condyle centre belongs at
#    x ~ -0.0126; at x = 0 it was at -0.0038 (8.8 mm too anterior), here -0.0128.
#  - with the condyles too far anterior the posterior condyles sat ~5 mm too
#    close to the plateaus in flexion (a flexion gap smaller than the extension
#    gap): the knee "sank" in flexion, the PCL, collaterals and capsule went
#    slack together and the knee floated (posterior drawer ~16 mm, internal
#    rotation up to 64 deg, no varus/valgus equilibrium at 75 deg). Moving the
#    sheet back by d widens the flexion gap by d sin(flexion) and leaves the
#    extension contact (the reference configuration) unchanged.
#  - checks of the result against the seed (kneesim-laxity): the PCL becomes
#    taut at ~30 deg of passive flexion (seed Chapter 4: "The PCL became taut at
#    about 30 deg of knee flexion"), the largest passive strain is in pPCL (seed:
#    12 % in pPCL), the ACL stays nearly isometric.
# The medial side is a compromise: Table 2's epicondylar attachments are 14 mm
# apart in AP (sMCL x ~ -0.002, LCL -0.0157), so one straight flexion axis
# cannot sit at both; moving the medial condyle less than the lateral made the
# PCL slack again and the knee laxer (tried: see FEMUR_MESH.md).
O_L = np.array([-0.009, -0.401, -0.001])
TIBIA_ORIGIN_F = np.array([0.0, -0.404, -0.001])

# --------------------------------------------------------- medio-lateral ---
# Figure 6 interpretation: medial condyle width 29 mm (item 3), notch 18 mm
# (item 5), lateral condyle width 32 mm (item 2) -> bicondylar cartilage
# width 79 mm (item 7 gives 80 mm for the bone).
Z_MED_OUT = -0.0385   # medial cartilage margin (L frame)
Z_MED_IN = -0.0095    # medial notch edge
Z_LAT_IN = 0.0085     # lateral notch edge
Z_LAT_OUT = 0.0405    # lateral cartilage margin
Z_GROOVE = 0.0010     # trochlear groove (sulcus) line, slightly lateral
NC_MED, NC_NOTCH, NC_LAT = 15, 8, 16          # grid columns per band

# ------------------------------------------------------------- sagittal ---
PHI_TOP = 25.0          # deg, proximal end of the trochlea (normal angle)
PHI_NOTCH = -55.0       # deg, anterior end (roof) of the intercondylar notch
N_TROCH_ROWS = 30       # cells between PHI_TOP and PHI_NOTCH
N_COND_ROWS = 62        # cells from PHI_NOTCH to the posterior ends
DPHI = (PHI_TOP - PHI_NOTCH) / N_TROCH_ROWS
PHI_END = PHI_NOTCH - N_COND_ROWS * DPHI   # ~ -220.6 deg, posterior condyle tops

# Radius of curvature of the sagittal profile vs normal angle (m).
R_KNOTS = np.array([25.0, 0.0, -45.0, -90.0, -135.0, -180.0, -225.0])
R_MED = np.array([0.034, 0.026, 0.033, 0.036, 0.026, 0.020, 0.019])
R_LAT = np.array([0.040, 0.030, 0.040, 0.030, 0.024, 0.020, 0.019])
# Distal-most point (phi = -90) of each side's base profile, L frame (revision 2).
XD_MED, XD_LAT = 0.0050, 0.0020
# Revision 3 (passive rotation): the condyles (phi <= -75 deg) move in
# x by CONDYLE_DX, the medial 2 mm anterior, the lateral 4 mm posterior, blended
# over -75 .. -25 deg into TROCHLEA_DX for the trochlea: the medial trochlea stays,
# the lateral one moves 3 mm back so the lateral AP depth (Figure 6 item 1,
# 69 mm) stays within 70 mm (69.65); its facet is then level with the medial
# one (42.05 vs 42.07 mm in L) instead of 3.0 mm in front. Shapes unchanged.
# Why: in passive flexion the tibia rotated internally 38.6 deg by 70 deg and
# moved 13 mm medially (cadavers: Most 2004, 13.8 +/- 10.2 deg at 90 deg about
# the geometric centre axis; Belvedere 2011, 4.8 +/- 2.8 mm medially). Measured
# cause (moments about the tibial axis along the path): the posterior-condyle
# (flexion-facet) centres lay on one ML line, x = -0.0129 medial / -0.0122
# lateral, i.e. the medial one 7 mm behind Table 2's sMCL femoral attachment
# (x = -0.0055); the anterior MCL bundles therefore stretched with flexion (aCM
# +6.5 % at 70 deg, its moment 0.38 N m internal; without aCM the rotation at
# 70 deg was 26.9 deg), while the lateral plateau carried almost nothing from
# 20 to 50 deg (0.1 N at 40 deg) and the tibia pivoted on the medial condyle.
# Now the centres are at x = -0.0109 / -0.0162: the posterior-condylar line is
# turned 6.9 deg (medial forward) about the vertical, between the 4 deg of the
# geometric centre axis and the 8 deg of Table 2's epicondylar line (LCL
# x = -0.0157 with LaPrade 2003's 3.1 mm; sMCL -0.0055 with LaPrade 2007's
# 4.8 mm; Most 2004: TEA and GCA 4.0 +/- 0.8 deg apart). Both plateaus now share
# the load through flexion: 21.1 deg at 70 deg, pPCL 14.6 %. Tried (FEMUR_MESH.md,
# "Revision 3"): medial only +4 mm (21.1 deg but pPCL 7.6 %, internal laxity
# 36 deg), +3/-3 (20.6 deg, pPCL 12.2 %, but internal laxity 27 deg at 30 deg,
# pMCL 16 % slack, no varus toe region at 60 deg), +2/-2 (24.6 deg at 70), +4/-2
# (19.0 deg, 5 deg of varus); more lateral shift tightens the PCL (-4 with +0:
# pPCL 17.5 %).
CONDYLE_DX_MED, CONDYLE_DX_LAT = 0.0020, -0.0040
TROCHLEA_DX_MED, TROCHLEA_DX_LAT = 0.0, -0.0030
# Condyle coronal convexity: lowest line and coronal radius.
ZC_MED, ZC_LAT = -0.0220, 0.0225
RCOR_MED, RCOR_LAT = 0.030, 0.028
# Trochlea: facet heights above the groove (m) and widths, edge roll-off.
D_MED, W_MED = 0.0035, 0.010
D_LAT, W_LAT = 0.0075, 0.012
EDGE_START_MED, EDGE_START_LAT = -0.020, 0.022
EDGE_DROP_MED, EDGE_DROP_LAT = 0.004, 0.004

# ------------------------------------------------------ tibial plateaus ---
# Tibia frame at full extension = femur axes, origin TIBIA_ORIGIN_F.
LAT_POST_SLOPE, LAT_SIDE_SLOPE = 7.0, 2.0    # deg: falls posteriorly / laterally
MED_POST_SLOPE, MED_SIDE_SLOPE = 2.0, 2.0    # deg: falls posteriorly / medially

# ------------------------------------------------------------- eminence ---
# Tibial eminence (not in the seed, see models/knee/EMINENCE.md): the
# medial face of the medial tibial spine and the lateral face of the lateral
# spine, each one more bounded plane of the same elastic-foundation contact,
# facing the inner (intercondylar) edge of its condyle. The femoral sheet has no
# notch walls: its condyles end at the notch edges (Z_MED_IN, Z_LAT_IN) 2-5 mm
# above their lowest lines, so a face meets the condyle's inner slope (about 15-23
# deg to the transverse plane there: the coronal convexity RCOR_*) near that edge.
#  - EMINENCE_FLANK_DEG: the face's inclination to the transverse plane. 30 deg:
#    a little steeper than the condyle's inner slope, so the two meet in a strip
#    that widens with penetration (the elastic foundation carries force by area;
#    a 60 deg face touches the edge along a line: measured 91-367 N while the
#    ACL-deficient tibia slid on from knee_tz -6.5 to -25.3 mm, EMINENCE.md). Not
#    a measured flank angle.
#  - EMINENCE_CLEARANCE: ML shift of the tibia from the design neutral (every
#    knee coordinate at its default: the tibia origin at (0, -0.404, -0.001) m in
#    the femur) at which the condyle's innermost triangle centroid reaches its
#    face: 6 mm, beyond the ACL-deficient knee's ML excursion in stance before its
#    slide (knee_tz -2 to -5.4 mm at 1.22-1.36 s, the design neutral
#    being -1.0 mm) and short of the
#    medial condyle reaching the medial plane's inner edge band (about 9 mm).
#  - EMINENCE_HEIGHT: tip height above the local plateau, 7 mm, in the 6-10 mm of
#    tibial spine heights (Sturnick et al. 2014, J Orthop Res 32:1451,
#    doi:10.1002/jor.22670, MRI of 176 knees; radiographic MTSH/LTSH, Int J Environ
#    Res Public Health 2022;19:15589); capped where a tip would pass the notch
#    midline (EMINENCE_TIP_Z), so the two faces never cross.
#  - AP span EMINENCE_X0 +- EMINENCE_HALF_AP: the middle 28 mm of the plateaus'
#    56 mm (lower_limb.toml), where the intercondylar tubercles stand between the
#    meniscal horn attachments.
EMINENCE_FLANK_DEG = 30.0
EMINENCE_CLEARANCE = 0.006
EMINENCE_HEIGHT = 0.007
EMINENCE_TIP_Z = {"medial": -0.0010, "lateral": 0.0000}
EMINENCE_BELOW = 0.0005       # the face starts this far below the plateau: no gap between the two
EMINENCE_X0, EMINENCE_HALF_AP = -0.008, 0.014
EMINENCE_MAX_DEPTH = 0.008    # deeper centroids do not count (the lateral condyle never qualifies)
EMINENCE_EDGE_BAND = 0.001    # C1 taper at the face's edges (CartilageContact.h)
PLATEAU_HALF_AP = 0.024
PLATEAU_HALF_ML = 0.016


def smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def pchip(xk, yk, x):
    """Shape-preserving piecewise cubic (Fritsch-Carlson); xk increasing."""
    xk = np.asarray(xk, float)
    yk = np.asarray(yk, float)
    h = np.diff(xk)
    d = np.diff(yk) / h
    m = np.zeros_like(yk)
    for k in range(1, len(xk) - 1):
        if d[k - 1] * d[k] > 0:
            w1, w2 = 2 * h[k] + h[k - 1], h[k] + 2 * h[k - 1]
            m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k])
    m[0], m[-1] = d[0], d[-1]
    x = np.clip(np.asarray(x, float), xk[0], xk[-1])
    k = np.clip(np.searchsorted(xk, x) - 1, 0, len(h) - 1)
    t = (x - xk[k]) / h[k]
    h00 = (2 * t + 1) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t * t * (3 - 2 * t)
    h11 = t * t * (t - 1)
    return h00 * yk[k] + h10 * h[k] * m[k] + h01 * yk[k + 1] + h11 * h[k] * m[k + 1]


def side_blend(z):
    """0 on the medial side, 1 on the lateral side, smooth across the notch."""
    return smoothstep((z - Z_MED_IN) / (Z_LAT_IN - Z_MED_IN))


def outline(phi):
    """Medial margin, medial notch edge, lateral notch edge, lateral margin (L)."""
    zmin = pchip([PHI_END, -200.0, -60.0, 0.0, PHI_TOP],
                 [-0.0340, -0.0385, -0.0385, -0.0260, -0.0140], phi)
    zmax = pchip([PHI_END, -200.0, -60.0, 0.0, PHI_TOP],
                 [0.0370, 0.0405, 0.0405, 0.0340, 0.0250], phi)
    # notch edges are fixed where the notch is; on the trochlea the two inner
    # grid lines relax to proportional spacing (no slivers where it narrows)
    frac_m = NC_MED / (NC_MED + NC_NOTCH + NC_LAT)
    frac_l = (NC_MED + NC_NOTCH) / (NC_MED + NC_NOTCH + NC_LAT)
    w = smoothstep((phi - PHI_NOTCH) / 30.0)
    zmi = (1 - w) * Z_MED_IN + w * (zmin + frac_m * (zmax - zmin))
    zli = (1 - w) * Z_LAT_IN + w * (zmin + frac_l * (zmax - zmin))
    return zmin, zmi, zli, zmax


def base_profiles(phis_deg, dy_med, dy_lat):
    """Sagittal base profile points (x, y) at the given normal angles, per side."""
    out = {}
    for side, rk, xd, yd, dxc, dxt in (
            ("med", R_MED, XD_MED, -0.023 + dy_med, CONDYLE_DX_MED, TROCHLEA_DX_MED),
            ("lat", R_LAT, XD_LAT, -0.023 + dy_lat, CONDYLE_DX_LAT, TROCHLEA_DX_LAT)):
        # fine grid that contains every requested angle and -90 exactly
        fine = np.unique(np.concatenate([
            np.linspace(PHI_END - 1.0, PHI_TOP + 1.0, 6001), phis_deg, [-90.0]]))
        psi = np.radians(fine)
        r = pchip(R_KNOTS[::-1], rk[::-1], fine)
        tx, ty = -np.sin(psi) * r, np.cos(psi) * r
        dpsi = np.diff(psi)
        cx = np.concatenate([[0.0], np.cumsum(0.5 * (tx[1:] + tx[:-1]) * dpsi)])
        cy = np.concatenate([[0.0], np.cumsum(0.5 * (ty[1:] + ty[:-1]) * dpsi)])
        i90 = np.searchsorted(fine, -90.0)
        # revision 3 shift, smooth in phi: condyles at and below -75 deg,
        # trochlea at and above -25 deg
        wt = smoothstep((fine - (-75.0)) / 50.0)
        x = xd + cx - cx[i90] + (1.0 - wt) * dxc + wt * dxt
        y = yd + cy - cy[i90]
        idx = np.searchsorted(fine, phis_deg)
        out[side] = (x[idx], y[idx])
    return out


def surface(phi_deg, z, base):
    """Surface points (L frame) for row angles phi_deg (n) x stations z (n, m)."""
    s = side_blend(z)
    bx = (1 - s) * base["med"][0][:, None] + s * base["lat"][0][:, None]
    by = (1 - s) * base["med"][1][:, None] + s * base["lat"][1][:, None]
    psi = np.radians(phi_deg)[:, None]
    nx, ny = np.cos(psi), np.sin(psi)
    # condyles: coronal convexity about each condyle's lowest line
    cond = -((1 - s) * (z - ZC_MED) ** 2 / (2 * RCOR_MED)
             + s * (z - ZC_LAT) ** 2 / (2 * RCOR_LAT))
    # trochlea: groove with a higher lateral and a lower medial facet
    u = z - Z_GROOVE
    facet = np.where(u > 0, D_LAT * (1 - np.exp(-(u / W_LAT) ** 2)),
                     D_MED * (1 - np.exp(-(u / W_MED) ** 2)))
    edge = -(EDGE_DROP_LAT * (np.clip(z - EDGE_START_LAT, 0, None) / (Z_LAT_OUT - EDGE_START_LAT)) ** 2
             + EDGE_DROP_MED * (np.clip(EDGE_START_MED - z, 0, None) / (EDGE_START_MED - Z_MED_OUT)) ** 2)
    troch = facet + edge
    wt = smoothstep((np.asarray(phi_deg)[:, None] - (-75.0)) / 50.0)
    off = (1 - wt) * cond + wt * troch
    x = bx + off * nx
    y = by + off * ny
    return np.stack([x, y, np.broadcast_to(z, x.shape)], axis=-1)


def build(dy_med=0.0, dy_lat=0.0):
    """Vertices (femur frame) and triangles (outward normals)."""
    n_rows = N_TROCH_ROWS + N_COND_ROWS
    phis = PHI_TOP - DPHI * np.arange(n_rows + 1)       # decreasing
    zmin, zmi, zli, zmax = outline(phis)
    cols = []
    for a, b, n, last in ((zmin, zmi, NC_MED, False), (zmi, zli, NC_NOTCH, False),
                          (zli, zmax, NC_LAT, True)):
        t = np.linspace(0, 1, n + 1) if last else np.linspace(0, 1, n + 1)[:-1]
        cols.append(a[:, None] + (b - a)[:, None] * t[None, :])
    z = np.concatenate(cols, axis=1)                    # (rows+1, ncols+1)
    base = base_profiles(phis, dy_med, dy_lat)
    P = surface(phis, z, base) + O_L
    nr, nc = P.shape[0], P.shape[1]
    j1, j2 = NC_MED, NC_MED + NC_NOTCH
    tris = []
    for i in range(nr - 1):
        notch_row = i >= N_TROCH_ROWS
        for j in range(nc - 1):
            if notch_row and j1 <= j < j2:
                continue
            a, b = i * nc + j, i * nc + j + 1
            c, d = (i + 1) * nc + j, (i + 1) * nc + j + 1
            # rows advance posteriorly (phi decreasing), columns laterally:
            # (a, b, c) is counter-clockwise seen from outside the bone
            tris.append((a, b, c))
            tris.append((b, d, c))
    V = P.reshape(-1, 3)
    T = np.array(tris, dtype=np.int64)
    used = np.unique(T)
    remap = -np.ones(len(V), dtype=np.int64)
    remap[used] = np.arange(len(used))
    return V[used], remap[T]


def plateau_frames():
    """Unit normal and anterior in-plane axis of each plateau, tibia frame.

    The plateau surface rises anteriorly (posterior slope) and falls away from
    the intercondylar eminence (lateral plateau lower laterally, medial plateau
    lower medially). Its upward normal therefore tilts posteriorly (-x) and
    towards the plateau's own outer side (+z lateral, -z medial).
    """
    out = {}
    for name, post, side, zs in (("lateral", LAT_POST_SLOPE, LAT_SIDE_SLOPE, +1.0),
                                 ("medial", MED_POST_SLOPE, MED_SIDE_SLOPE, -1.0)):
        a, b = math.radians(post), math.radians(side)
        ant = np.array([math.cos(a), math.sin(a), 0.0])          # rises anteriorly
        out_ml = np.array([0.0, -math.sin(b), zs * math.cos(b)])  # falls outward
        n = np.cross(ant, out_ml) if zs < 0 else np.cross(out_ml, ant)
        n /= np.linalg.norm(n)
        if n[1] < 0:
            n = -n
        out[name] = (n, ant)
    return out


def support_points(V, frames):
    """Vertex of each condyle that goes deepest along -normal (tibia frame)."""
    VT = V - TIBIA_ORIGIN_F
    res = {}
    for name, zs in (("lateral", 1.0), ("medial", -1.0)):
        n, _ = frames[name]
        m = (VT[:, 2] * zs > 0.005) & (VT[:, 1] < 0.01)
        k = np.argmin(VT[m] @ n)
        res[name] = VT[m][k]
    return res


def place(frames):
    """Shift each condyle vertically so it touches its plateau at y_T = PLATEAU_Y_T."""
    V, T, origins, dy = place_offsets(frames)
    return V, T, origins


def place_offsets(frames):
    """Mesh, plateau origins and the per-condyle vertical shifts (m)."""
    dy = {"medial": 0.0, "lateral": 0.0}
    for _ in range(4):
        V, T = build(dy["medial"], dy["lateral"])
        sp = support_points(V, frames)
        origins = {}
        for name in sp:
            n, _ = frames[name]
            o = np.array([round(sp[name][0], 4), PLATEAU_Y_T, round(sp[name][2], 4)])
            d = (sp[name] - o) @ n           # signed distance of deepest vertex
            dy[name] -= d / n[1]
            origins[name] = o
    V, T = build(dy["medial"], dy["lateral"])
    return V, T, origins, dy


def tri_normals(V, T):
    e1 = V[T[:, 1]] - V[T[:, 0]]
    e2 = V[T[:, 2]] - V[T[:, 0]]
    return np.cross(e1, e2)


def write_stl(path, V, T):
    N = tri_normals(V, T)
    N = N / np.linalg.norm(N, axis=1)[:, None]
    rec = np.zeros(len(T), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    rec["n"] = N
    rec["v"] = V[T]
    header = b"kneesim default femur cartilage (right knee), femur frame, metres"
    with open(path, "wb") as f:
        f.write(header.ljust(80, b" "))
        f.write(struct.pack("<I", len(T)))
        f.write(rec.tobytes())


def measure(V, T, origins, frames):
    """Closed-form dimensions of the generated mesh (mm)."""
    L = V - O_L
    z = L[:, 2]
    cond = L[:, 1] < -0.005          # distal/posterior condyle region
    med = cond & (z < Z_MED_IN + 1e-6)
    lat = cond & (z > Z_LAT_IN - 1e-6)
    VT = V - TIBIA_ORIGIN_F
    sp = {}
    for name in ("medial", "lateral"):
        n, _ = frames[name]
        zs = 1.0 if name == "lateral" else -1.0
        m = VT[:, 2] * zs > 0.005
        k = np.argmin((VT[m] - origins[name]) @ n)
        sp[name] = VT[m][k]
    troch = L[:, 1] > 0.0
    dims = {
        "triangles": int(len(T)),
        "vertices": int(len(V)),
        "bicondylar_width_mm": 1e3 * float(z.max() - z.min()),
        "medial_condyle_width_mm": 1e3 * float(z[med].max() - z[med].min()),
        "lateral_condyle_width_mm": 1e3 * float(z[lat].max() - z[lat].min()),
        "notch_width_mm": 1e3 * float(z[lat].min() - z[med].max()),
        "ap_depth_mm": 1e3 * float(L[:, 0].max() - L[:, 0].min()),
        "lateral_ap_mm": 1e3 * float(L[z > 0.012, 0].max() - L[z > 0.012, 0].min()),
        "medial_ap_mm": 1e3 * float(L[z < -0.012, 0].max() - L[z < -0.012, 0].min()),
        "height_mm": 1e3 * float(L[:, 1].max() - L[:, 1].min()),
        "trochlea_lateral_facet_x_mm": 1e3 * float(L[troch & (z > 0.01), 0].max()),
        "trochlea_medial_facet_x_mm": 1e3 * float(L[troch & (z < -0.008), 0].max()),
        "area_mm2": 0.5e6 * float(np.linalg.norm(tri_normals(V, T), axis=1).sum()),
        "contact_point_medial_T_m": [round(float(c), 6) for c in sp["medial"]],
        "contact_point_lateral_T_m": [round(float(c), 6) for c in sp["lateral"]],
        "bbox_min_F_m": [round(float(c), 6) for c in V.min(0)],
        "bbox_max_F_m": [round(float(c), 6) for c in V.max(0)],
    }
    for k, v in list(dims.items()):
        if isinstance(v, float):
            dims[k] = round(v, 2)
    return dims


def plateau_height(origins, frames, name, x, z):
    """y_T of a plateau plane above (x, z)."""
    n, _ = frames[name]
    o = origins[name]
    return o[1] - (n[0] * (x - o[0]) + n[2] * (z - o[2])) / n[1]


def eminence_faces(V, T, origins, frames):
    """The two eminence faces (tibia frame at the design neutral): per side the
    condyle's inner-edge point (lowest innermost triangle centroid over the AP
    span), the face through the point EMINENCE_CLEARANCE towards the midline
    from it, its rectangle from EMINENCE_BELOW under the plateau to the tip."""
    C = V[T].mean(axis=1) - TIBIA_ORIGIN_F
    N = tri_normals(V, T)
    N = N / np.linalg.norm(N, axis=1)[:, None]
    a = math.radians(EMINENCE_FLANK_DEG)
    out = {}
    for name, zs in (("medial", -1.0), ("lateral", 1.0)):
        on = (C[:, 2] * zs > 0) & (N[:, 1] < -0.5) & (np.abs(C[:, 0] - EMINENCE_X0) <= EMINENCE_HALF_AP)
        inner = C[on][np.abs(C[on][:, 2] - (C[on][:, 2] * -zs).max() * -zs) < 1e-4]
        e = inner[np.argmin(inner[:, 1])]
        yp = plateau_height(origins, frames, name, e[0], e[2])
        z0 = e[2] - zs * EMINENCE_CLEARANCE            # the face passes (z0, e_y)
        z_at = lambda y: z0 - zs * (y - e[1]) / math.tan(a)
        yb, yt = yp - EMINENCE_BELOW, yp + EMINENCE_HEIGHT
        zt = z_at(yt)
        if -zs * (zt - EMINENCE_TIP_Z[name]) > 0:       # would pass the notch midline
            zt = EMINENCE_TIP_Z[name]
            yt = e[1] - zs * (zt - z0) * math.tan(a)
        zb = z_at(yb)
        normal = np.array([0.0, math.cos(a), zs * math.sin(a)])
        out["eminence_" + name] = {
            "edge_point_T": e, "origin_T": np.array([EMINENCE_X0, 0.5 * (yb + yt), 0.5 * (zb + zt)]),
            "normal_T": normal, "anterior_T": np.array([1.0, 0.0, 0.0]),
            "half_ml": 0.5 * math.hypot(zt - zb, yt - yb), "tip_height": yt - yp, "base_z": zb, "tip_z": zt}
    return out


def write_plateaus(path, origins, frames, eminence):
    lines = [
        "# kneesim tibial plateau planes (right knee), written by",
        "# tools/femur_mesh/generate_femur_cartilage.py -- do not edit by hand.",
        "#",
        "# All vectors in the TIBIA frame (x anterior, y superior, z lateral; at full",
        "# extension aligned with the femur, origin at (0, -0.404, -0.001) m in the femur).",
        "# SI units (m). normal_T: unit upward normal (the side the femur is on);",
        "# penetration of a femur point p_T = dot(origin_T - p_T, normal_T) > 0.",
        "# anterior_T: unit in-plane axis pointing anteriorly; the lateral in-plane axis is",
        "# cross(anterior_T, normal_T) (points +z). The rectangle is centred on origin_T,",
        "# half_ap along anterior_T, half_ml along the lateral axis.",
        "#",
        "# Slope conventions (Shelburne 2006 / Garg & Walker 1990): the plateau is higher",
        "# anteriorly than posteriorly ('posterior slope'), so anterior_T rises",
        "# (anterior_T.y = sin(slope) > 0) and the normal tilts POSTERIORLY (normal_T.x < 0).",
        "# Lateral plateau '2 deg laterally' = lower laterally: normal tilts laterally (+z);",
        "# medial plateau '2 deg medially' = lower medially: normal tilts medially (-z).",
        "# Origins: under each condyle's contact point at full extension (the femur vertex",
        "# deepest along -normal, x and z rounded to 0.1 mm), at y_T = %.3f (the tibia" % PLATEAU_Y_T,
        "# origin is inside the condyles, 0.404 m below the femoral head centre): both",
        "# condyles touch their plane with zero penetration and the tibia is not abducted.",
        "",
    ]
    for name, post, side in (("lateral", LAT_POST_SLOPE, LAT_SIDE_SLOPE),
                             ("medial", MED_POST_SLOPE, MED_SIDE_SLOPE)):
        n, ant = frames[name]
        o = origins[name]
        fmt = lambda v: "[" + ", ".join("%.6f" % c for c in v) + "]"
        lines += [
            "[%s]" % name,
            "posterior_slope_deg = %.1f" % post,
            "%s_slope_deg = %.1f   # falls %sly" % ("lateral" if name == "lateral" else "medial",
                                                  side, name),
            "origin_T = %s" % fmt(o),
            "normal_T = %s" % fmt(n),
            "anterior_T = %s" % fmt(ant),
            "half_ap = %.4f" % PLATEAU_HALF_AP,
            "half_ml = %.4f" % PLATEAU_HALF_ML,
            "",
        ]
    lines += [
        "# Tibial eminence faces (optional, not the seed's: models/knee/EMINENCE.md).",
        "# Inclined %.0f deg to the transverse plane, facing the condyle's inner edge" % EMINENCE_FLANK_DEG,
        "# (edge_point_T: its lowest innermost triangle centroid at the design neutral),",
        "# which reaches the face after a %.0f mm tibial shift towards that side." % (1e3 * EMINENCE_CLEARANCE),
        "# half_ml runs along cross(normal_T, anterior_T) from %.1f mm under the plateau" % (1e3 * EMINENCE_BELOW),
        "# to the tip (tip_height above the plateau at the edge point).",
        "",
    ]
    for name in ("eminence_medial", "eminence_lateral"):
        e = eminence[name]
        fmt = lambda v: "[" + ", ".join("%.6f" % c for c in v) + "]"
        lines += [
            "[%s]" % name,
            "flank_deg = %.1f" % EMINENCE_FLANK_DEG,
            "clearance_m = %.4f" % EMINENCE_CLEARANCE,
            "edge_point_T = %s" % fmt(e["edge_point_T"]),
            "tip_height_m = %.5f" % e["tip_height"],
            "base_z_m = %.5f" % e["base_z"],
            "tip_z_m = %.5f" % e["tip_z"],
            "origin_T = %s" % fmt(e["origin_T"]),
            "normal_T = %s" % fmt(e["normal_T"]),
            "anterior_T = %s" % fmt(e["anterior_T"]),
            "half_ap = %.4f" % EMINENCE_HALF_AP,
            "half_ml = %.5f" % e["half_ml"],
            "max_depth = %.4f" % EMINENCE_MAX_DEPTH,
            "edge_band = %.4f" % EMINENCE_EDGE_BAND,
            "",
        ]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=os.path.join(here, "..", "..", "models", "knee"))
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    frames = plateau_frames()
    V, T, origins = place(frames)
    write_stl(os.path.join(args.out_dir, "femur_cartilage.stl"), V, T)
    dims = measure(V, T, origins, frames)
    dims["plateau_origin_lateral_T_m"] = [round(float(c), 6) for c in origins["lateral"]]
    dims["plateau_origin_medial_T_m"] = [round(float(c), 6) for c in origins["medial"]]
    with open(os.path.join(args.out_dir, "femur_cartilage_dims.json"), "w") as f:
        json.dump(dims, f, indent=2, sort_keys=True)
        f.write("\n")
    write_plateaus(os.path.join(args.out_dir, "plateaus.toml"), origins, frames, eminence_faces(V, T, origins, frames))
    for k in sorted(dims):
        print("%-32s %s" % (k, dims[k]))


if __name__ == "__main__":
    main()
