#!/usr/bin/env python3
"""Checks models/lower_limb/*.toml against the seed dissertation text itself.

The seed's Appendix B (Tables 20-25, the joint-axis sentences, the Eq 11 notes)
is parsed here with regular expressions, independently of the TOML, and every
number in the TOML is compared with it. Structure checks follow (kinematic tree,
bodies of path points, wrap surfaces and ranges), then the knee pieces are
compared with models/knee/knee.toml. Prints PASS/FAIL per check; exits 1 on any
failure. Run from the source root with /usr/bin/python3 (needs only tomllib).
"""
import math
import os
import re
import sys
import tomllib

SRC = os.environ.get("KNEESIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODEL_DIR = os.path.join(SRC, "models", "lower_limb")
MODEL = os.path.join(MODEL_DIR, "lower_limb.toml")
ACLD = os.path.join(MODEL_DIR, "lower_limb_acl_deficient.toml")
KNEE = os.path.join(SRC, "models", "knee", "knee.toml")


def find_seed():
    cands = []
    if os.environ.get("KNEESIM_SEED_FILE"):
        cands.append(os.environ["KNEESIM_SEED_FILE"])
    for root in (os.path.join(SRC, "..", "shared", "seed"), "/work/shared/seed"):
        if os.path.isdir(root):
            cands += [os.path.join(root, f) for f in sorted(os.listdir(root)) if f.endswith(".txt")]
    for c in cands:
        try:
            with open(c, encoding="utf-8") as f:
                t = f.read()
        except OSError:
            continue
        if "Appendix B: Lower Extremity Model" in t and "Table 25: Muscle properties" in t:
            return c, t
    return None, None


failures = 0
checks = 0


def check(ok, what, detail=""):
    global failures, checks
    checks += 1
    if ok:
        print("PASS", what)
    else:
        failures += 1
        print("FAIL", what, ("-- " + detail) if detail else "")
    return ok


def close(a, b, tol=1e-9):
    return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=tol)


def vclose(a, b, tol=1e-9):
    return len(a) == len(b) and all(close(x, y, tol) for x, y in zip(a, b))


def vec(s):
    return [float(x) for x in s.split(",")]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def neg(a):
    return [-x for x in a]


# ------------------------------------------------------------------ seed
seed_path, seed = find_seed()
if seed is None:
    print("FAIL seed text with Appendix B not found (set KNEESIM_SEED_FILE)")
    sys.exit(1)
app_b = seed[seed.index("Appendix B: Lower Extremity Model"):]
app_b = app_b[:app_b.index("Appendix C")]


def section(text, start, end):
    i = text.index(start)
    j = text.index(end, i)
    return text[i:j]


NUM = r"-?\d+(?:\.\d+)?"
VEC = r"\(\s*(" + NUM + r"\s*,\s*" + NUM + r"\s*,\s*" + NUM + r")\s*\)"

# Table 20: segment, mass, Ixx, Iyy, Izz
t20 = section(app_b, "Table 20:", "Bone embedded reference frames")
seg_name = {"Pelvis": "pelvis", "Femur": "femur", "Tibia": "tibia", "Patella": "patella",
            "Talus": "talus", "Calcaneus": "calcaneus", "Toes": "toes"}
table20 = {}
for m in re.finditer(r"^(\w+)[^\t\n]*\t(" + NUM + r")\tl _\{xx\} = (" + NUM + r") l _\{yy\} = (" + NUM
                     + r") l _\{zz\} = (" + NUM + r")\s*$", t20, re.M):
    table20[seg_name[m.group(1)]] = (float(m.group(2)), [float(m.group(i)) for i in (3, 4, 5)])

# Table 21: joint, body, inboard body, body->joint, inboard->joint
t21 = section(app_b, "Table 21:", "The pelvis was connected")
table21 = {}
for m in re.finditer(r"^([\w/]+)\t(\w+)\t(\w+)\t" + VEC + r"\t" + VEC + r"\s*$", t21, re.M):
    table21[m.group(1)] = dict(body=m.group(2).lower(), inboard=m.group(3).lower(),
                               body_to_joint=vec(m.group(4)), inboard_to_joint=vec(m.group(5)))


def axis_terms(expr):
    a = {"x": 0.0, "y": 0.0, "z": 0.0}
    for sign, num, c in re.findall(r"([+-]?)\s*(\d+(?:\.\d+)?)\\mathbf\{([xyz])\}", expr.replace(" ", "")):
        a[c] = float(num) * (-1 if sign == "-" else 1)
    return [a["x"], a["y"], a["z"]]


axes = {}
m = re.search(r"ankle joint was modeled as a pin joint.*?about a vector defined as \$([^$]+)\$ in the (\w+) reference frame", app_b, re.S)
if m:
    axes["ankle"] = (axis_terms(m.group(1)), m.group(2))
m = re.search(r"subtalar joint was also defined as a pin joint about a vector \$([^$]+)\$ defined in the (\w+) frame", app_b, re.S)
if m:
    axes["subtalar"] = (axis_terms(m.group(1)), m.group(2))
m = re.search(r"metatarsophalangeal a pin joint about a vector \$([^$]+)\$ defined in the (\w+) frame", app_b, re.S)
if m:
    axes["mtp"] = (axis_terms(m.group(1)), m.group(2))

# Tables 22-24: wrap objects
wraps_seed = {}
for tab, body, nxt in (("Table 22:", "pelvis", "Table 23:"), ("Table 23:", "femur", "Table 24:"),
                       ("Table 24:", "tibia", "The muscles were modeled")):
    txt = section(app_b, tab, nxt)
    for line in txt.splitlines():
        g = re.match(r"^([A-Z][^\t]*)\t(Ellipsoid|Cylinder) with radius (?:" + VEC + r"|(" + NUM + r"))\t(.*)$", line)
        if not g:
            continue
        rot = re.search(r"rotated by " + VEC, g.group(5))
        tr = re.search(r"[Tt]ranslated " + VEC, g.group(5))
        wraps_seed[g.group(1).split()[0]] = dict(
            body=body, kind=g.group(2),
            radii=vec(g.group(3)) if g.group(3) else [float(g.group(4))],
            rotation=vec(rot.group(1)) if rot else [0.0, 0.0, 0.0],
            translation=vec(tr.group(1)) if tr else None)

# Eq 11 notes
m1 = re.search(r"passive muscle strain at maximum isometric force, .{0,20}, was set to (" + NUM
               + r") for all muscles except for the rectus femoris and vastii, which were set at (" + NUM + r")", app_b)
m2 = re.search(r"The shape factor, k\^\{PE\} , was (" + NUM + r") for all muscles but (" + NUM + r") for the vastii", app_b)
eps_default, eps_rf_vastii = (float(m1.group(1)), float(m1.group(2))) if m1 else (None, None)
kpe_default, kpe_vastii = (float(m2.group(1)), float(m2.group(2))) if m2 else (None, None)

# Table 25: muscle rows (the table repeats its header row at every page break)
t25 = app_b[app_b.index("Table 25: Muscle properties"):]
BODIES = "pelvis|femur|tibia|patella|talus|calcaneus|toes"
table25 = []
header_rows = 0
for line in t25.splitlines()[1:]:
    if line.startswith("Muscle\t"):
        header_rows += 1
        continue
    g = re.match(r"^([A-Z][a-z]+(?: [a-z]+)*)\t(" + NUM + r")\t(" + NUM + r")\t(" + NUM + r")\t(" + NUM + r")\t(.*)$", line)
    if not g:
        continue
    pts = [(b, vec(v)) for v, b in re.findall(VEC + r"\s*(" + BODIES + r")", g.group(6))]
    table25.append(dict(label=g.group(1), F=float(g.group(2)), lopt_cm=float(g.group(3)),
                        lts_cm=float(g.group(4)), penn=float(g.group(5)), path=pts,
                        npoints_text=g.group(6).count("(")))

# ------------------------------------------------------------------ seed parse sanity
check(len(table20) == 7, "seed Table 20 parsed: 7 segments", str(sorted(table20)))
check(len(table21) == 7, "seed Table 21 parsed: 7 joints", str(sorted(table21)))
check(len(axes) == 3, "seed joint-axis sentences parsed (ankle, subtalar, mtp)", str(axes))
check(len(wraps_seed) == 8, "seed Tables 22-24 parsed: 8 wrap objects", str(sorted(wraps_seed)))
check(None not in (eps_default, eps_rf_vastii, kpe_default, kpe_vastii), "seed Eq 11 notes parsed (eps0M, kPE)")
check(len(table25) == 44, "seed Table 25 parsed: 44 muscle rows", "got %d" % len(table25))
check(header_rows >= 1, "seed Table 25 has repeated header rows (page breaks) that were skipped", str(header_rows))
check(all(len(r["path"]) == r["npoints_text"] and len(r["path"]) >= 2 for r in table25),
      "seed Table 25: every '(x, y, z) body' attachment parsed")

# ------------------------------------------------------------------ TOML
with open(MODEL, "rb") as f:
    model = tomllib.load(f)
with open(KNEE, "rb") as f:
    knee = tomllib.load(f)
with open(ACLD, "rb") as f:
    acld = tomllib.load(f)

bodies = {b["name"]: b for b in model.get("bodies", [])}
joints = {j["name"]: j for j in model.get("joints", [])}

# --- bodies: Table 20 masses/inertias, Table 21 mass centres
check(set(bodies) == set(table20), "bodies are exactly the Table 20 segments", str(sorted(bodies)))
for name, (mass, inertia) in table20.items():
    b = bodies.get(name)
    if b is None:
        continue
    check(close(b["mass_kg"], mass), "%s mass %.6g kg (Table 20)" % (name, mass), str(b["mass_kg"]))
    check(vclose(b["inertia_kg_m2"], inertia), "%s central inertias %s (Table 20)" % (name, inertia), str(b["inertia_kg_m2"]))
for jn, row in table21.items():
    b = bodies.get(row["body"])
    if b is None:
        check(False, "Table 21 body %s exists in the model" % row["body"])
        continue
    check(vclose(b["mass_center_m"], neg(row["body_to_joint"]), 1e-12),
          "%s mass centre = -(body to joint) of %s (Table 21)" % (row["body"], jn), str(b["mass_center_m"]))

# --- joints: Table 21 locations (parent mass centre + inboard body to joint), axes
def com(body):
    return [0.0, 0.0, 0.0] if body == "ground" else neg(table21_by_body[body]["body_to_joint"])


table21_by_body = {r["body"]: r for r in table21.values()}
expected_joint = {  # our joint name -> (Table 21 row, type)
    "ground_pelvis": ("Pelvis/ground", "bushing_312"),
    "hip": ("Hip", "gimbal_312"),
    "ankle": ("Ankle", "pin"),
    "subtalar": ("Subtalar", "pin"),
    "mtp": ("Metatarsophalangeal", "pin"),
    "tibiofemoral": ("Tibiofemoral", "tibiofemoral_6dof"),
    "patellofemoral": ("Patellofemoral", "patellofemoral_path"),
}
check(set(joints) == set(expected_joint), "joints are the 7 Table 21 joints", str(sorted(joints)))
for jn, (row_name, jtype) in expected_joint.items():
    j = joints.get(jn)
    row = table21.get(row_name)
    if j is None or row is None:
        continue
    check(j["type"] == jtype, "%s type %s" % (jn, jtype), j["type"])
    check(j["child"] == row["body"] and j["parent"] == row["inboard"],
          "%s joins %s (child) to %s (parent) as Table 21" % (jn, row["body"], row["inboard"]),
          "%s -> %s" % (j["parent"], j["child"]))
    if jtype in ("tibiofemoral_6dof", "patellofemoral_path"):
        continue  # Table 21's knee vectors put the knee at the femoral head: knee.toml rules (below)
    expect = add(com(row["inboard"]), row["inboard_to_joint"])
    check(vclose(j.get("location_in_parent_m", [0, 0, 0]), expect, 1e-12),
          "%s location in %s = parent mass centre + inboard vector = %s" % (jn, row["inboard"], [round(x, 6) for x in expect]),
          str(j.get("location_in_parent_m")))
ncoord = {"bushing_312": 6, "gimbal_312": 3, "pin": 1}
for jn, j in joints.items():
    if j["type"] in ncoord:
        check(len(j.get("coordinate_names", [])) == ncoord[j["type"]], "%s has %d coordinate names" % (jn, ncoord[j["type"]]))
frame_of = {"tibial": "tibia", "talus": "talus", "calcaneal": "calcaneus"}
for jn, (ax, frame) in axes.items():
    j = joints.get(jn, {})
    check(vclose(j.get("axis", []), ax, 1e-12), "%s axis %s (Appendix B text)" % (jn, ax), str(j.get("axis")))
    check(frame_of.get(frame) == j.get("parent"), "%s axis frame (%s) is the joint's parent frame" % (jn, frame), str(j.get("parent")))

# The Table 21 knee vectors really are inconsistent (documented in README.md)
tf = table21.get("Tibiofemoral")
if tf:
    check(vclose(add(com("femur"), tf["inboard_to_joint"]), [0, 0, 0], 1e-12),
          "seed inconsistency still present: Table 21 tibiofemoral joint lands on the femur origin (so knee.toml's -0.404 m is used)")

# Standing height: calcaneus origin (lowest posterior heel point) near y = 0 with all rotations 0
gp = joints.get("ground_pelvis", {})
heel = gp.get("default_translation_m", [0, 0, 0])[1] + joints["hip"]["location_in_parent_m"][1] \
    + joints["tibiofemoral"]["default_translation_m"][1] + joints["ankle"]["location_in_parent_m"][1] \
    + joints["subtalar"]["location_in_parent_m"][1]
check(0.0 <= heel <= 0.01, "default pose: calcaneus origin %.4f m above the ground plane (0 to 10 mm)" % heel)
check(vclose(gp.get("default_rotations_deg", [0, 0, 0]), [0, 0, 0]), "default pelvis rotations 0")

# --- wrap surfaces: Tables 22-24
surf_of = {"Iliacus": "iliacus_ellipsoid", "Gluteus": "gluteus_maximus_ellipsoid",
           "Pectineus": "pectineus_ellipsoid", "Vastii": "vastii_cylinder",
           "Gastrocnemius": "gastrocnemius_cylinder", "Gracilis": "gracilis_ellipsoid",
           "Semimembranosus": "semimembranosus_ellipsoid", "Semitendinosus": "semitendinosus_ellipsoid"}
surfaces = {}
for s in model.get("wrap_ellipsoids", []):
    surfaces[s["name"]] = dict(s, kind="Ellipsoid")
for s in model.get("wrap_cylinders", []):
    surfaces[s["name"]] = dict(s, kind="Cylinder")
check(set(surfaces) == set(surf_of.values()), "wrap surfaces are the 8 of Tables 22-24", str(sorted(surfaces)))
for key, sw in wraps_seed.items():
    s = surfaces.get(surf_of.get(key, ""), None)
    if s is None:
        check(False, "wrap object %s of Tables 22-24 present" % key)
        continue
    nm = s["name"]
    if key == "Gastrocnemius":
        # Documented change (lower_limb.toml): Table 23's ellipsoid
        # becomes a cylinder along its long axis, in its frame, with its
        # superior-inferior semi-axis as the radius, wrapped posteriorly.
        check(sw["kind"] == "Ellipsoid" and s["kind"] == "Cylinder" and s["body"] == sw["body"],
              "%s: the seed's %s ellipsoid, as a cylinder on the same bone" % (nm, sw["body"]))
        check(abs(s.get("radius_m", 0) - sw["radii"][1]) < 1e-12 and sw["radii"][2] == max(sw["radii"]),
              "%s radius = the ellipsoid's y semi-axis %s, axis = its longest (z) axis" % (nm, sw["radii"][1]))
        check(s.get("quadrant") == "-x", "%s wraps its posterior (-x) side" % nm, str(s.get("quadrant")))
    else:
        check(s["kind"] == sw["kind"] and s["body"] == sw["body"], "%s is a %s on the %s" % (nm, sw["kind"].lower(), sw["body"]))
        radii = s.get("radii_m") if s["kind"] == "Ellipsoid" else [s.get("radius_m")]
        check(vclose(radii, sw["radii"], 1e-12), "%s radius %s" % (nm, sw["radii"]), str(radii))
    check(vclose(s.get("rotation_xyz_deg", [0, 0, 0]), sw["rotation"], 1e-12), "%s XYZ body rotation %s deg" % (nm, sw["rotation"]))
    check(vclose(s.get("translation_m", []), sw["translation"], 1e-12), "%s translation %s" % (nm, sw["translation"]))
vc = surfaces.get("vastii_cylinder", {})
knee_vc = [c for c in knee.get("wrap_cylinders", []) if c.get("name") == "vastii_cylinder"]
check(bool(knee_vc) and vc.get("quadrant") == knee_vc[0].get("quadrant"),
      "vastii_cylinder quadrant as knee.toml's (%s)" % (knee_vc[0].get("quadrant") if knee_vc else "?"))

# --- muscles: Table 25
muscles = model.get("muscles", [])
names = [m["name"] for m in muscles]
check(len(muscles) == 44, "44 muscles", str(len(muscles)))
check(len(set(names)) == len(names), "muscle names unique")


def snake(label):
    return re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_")


check(names == [snake(r["label"]) for r in table25], "muscle names are Table 25's, snake_case, in table order")
by_name = {m["name"]: m for m in muscles}
vastii = {"vastus_intermedius", "vastus_lateralis", "vastus_medialis"}
# Via points added to Table 25's paths to meet published moment arms (the
# reasons are next to the data in lower_limb.toml): muscle -> (index, point).
added_via_points = {"tensor_fascia_latae": (2, ("femur", [0.005, -0.38, 0.045]))}
for r in table25:
    nm = snake(r["label"])
    m = by_name.get(nm)
    if m is None:
        check(False, "muscle %s present" % nm)
        continue
    ok = close(m["max_isometric_force_N"], r["F"]) and close(m["optimal_fiber_length_m"], r["lopt_cm"] / 100, 1e-12) \
        and close(m["tendon_slack_length_m"], r["lts_cm"] / 100, 1e-12) and close(m["pennation_deg"], r["penn"])
    check(ok, "%s F0 %g N, lopt %g cm, lts %g cm, pennation %g deg" % (nm, r["F"], r["lopt_cm"], r["lts_cm"], r["penn"]),
          "%s %s %s %s" % (m["max_isometric_force_N"], m["optimal_fiber_length_m"], m["tendon_slack_length_m"], m["pennation_deg"]))
    path = [(p["body"], p["point_m"]) for p in m["path"]]
    if nm in added_via_points:  # documented additions (lower_limb.toml): compare the rest
        i, via = added_via_points[nm]
        check(len(path) > i and path[i][0] == via[0] and vclose(path[i][1], via[1], 1e-12),
              "%s: the documented via point %s %s at index %d" % (nm, via[0], via[1], i), str(path))
        path = path[:i] + path[i + 1:]
    ok = len(path) == len(r["path"]) and all(b1 == b2 and vclose(v1, v2, 1e-12) for (b1, v1), (b2, v2) in zip(path, r["path"]))
    check(ok, "%s path: %d points, bodies and coordinates as Table 25" % (nm, len(r["path"])),
          "toml %s vs seed %s" % (path, r["path"]))
    e_exp = eps_rf_vastii if (nm in vastii or nm == "rectus_femoris") else eps_default
    k_exp = kpe_vastii if nm in vastii else kpe_default
    check(close(m.get("passive_strain_at_one_norm_force", 0.6), e_exp) and close(m.get("passive_shape", 4.0), k_exp),
          "%s eps0M %g, kPE %g (Eq 11 notes)" % (nm, e_exp, k_exp))
for nm in ("rectus_femoris",) + tuple(sorted(vastii)):
    m = by_name.get(nm, {"path": [{"body": ""}]})
    check(m["path"][-1]["body"] == "patella", "%s inserts on the patella" % nm)

# --- structure
parent_of = {j["child"]: j["parent"] for j in model["joints"]}
check(len(parent_of) == len(model["joints"]), "each body has exactly one joint to its parent")


def chain_to_ground(b):
    seen = [b]
    while b != "ground":
        b = parent_of.get(b)
        if b is None or b in seen:
            return None
        seen.append(b)
    return seen


check(all(chain_to_ground(b) for b in bodies), "every body is reached from ground through joints")
check(all(j["parent"] in bodies or j["parent"] == "ground" for j in model["joints"]), "every joint parent exists")
bad = [(m["name"], p["body"]) for m in muscles for p in m["path"] if p["body"] not in bodies]
check(not bad, "every muscle path point's body exists", str(bad))
bad = [s["name"] for s in surfaces.values() if s["body"] not in bodies]
check(not bad, "every wrap surface's body exists", str(bad))


def bodies_between(b1, b2):
    c1, c2 = chain_to_ground(b1) or [], chain_to_ground(b2) or []
    common = next((x for x in c1 if x in c2), "ground")
    return set(c1[:c1.index(common) + 1]) | set(c2[:c2.index(common) + 1])


for m in muscles:
    n = len(m["path"])
    for w in m.get("wraps", []):
        s = surfaces.get(w["surface"])
        fp, tp = w.get("from_point", 0), w.get("to_point", -1)
        check(s is not None, "%s wrap surface %s exists" % (m["name"], w["surface"]))
        check(0 <= fp < n and (tp == -1 or fp < tp < n), "%s wrap %s range %d..%d valid for %d points" % (m["name"], w["surface"], fp, tp, n))
        if s is None:
            continue
        last = n - 1 if tp == -1 else tp
        span = set()
        for i in range(fp, last):
            span |= bodies_between(m["path"][i]["body"], m["path"][i + 1]["body"])
        check(s["body"] in span, "%s wrap %s: its body (%s) lies on the chain spanned by points %d..%d" % (m["name"], w["surface"], s["body"], fp, last))

# Which muscles wrap what (the brief's anatomy; README.md documents the choices)
expect_wraps = {
    "vastus_intermedius": ("vastii_cylinder", 1, 2), "vastus_lateralis": ("vastii_cylinder", 1, 2),
    "vastus_medialis": ("vastii_cylinder", 1, 2), "rectus_femoris": ("vastii_cylinder", 0, 1),
    "gastrocnemius_lateral_head": ("gastrocnemius_cylinder", 0, 1), "gastrocnemius_medial_head": ("gastrocnemius_cylinder", 0, 1),
    "gracilis": ("gracilis_ellipsoid", 0, 2), "semimembranosus": ("semimembranosus_ellipsoid", 0, 1),
    "semitendinosus": ("semitendinosus_ellipsoid", 0, 2), "iliacus": ("iliacus_ellipsoid", 0, 2),
    "gluteus_maximus_superior": ("gluteus_maximus_ellipsoid", 1, 2), "gluteus_maximus_middle": ("gluteus_maximus_ellipsoid", 1, 2),
    "gluteus_maximus_inferior": ("gluteus_maximus_ellipsoid", 1, 2), "pectineus": ("pectineus_ellipsoid", 0, 1),
}
got = {m["name"]: [(w["surface"], w.get("from_point", 0), w.get("to_point", -1)) for w in m.get("wraps", [])] for m in muscles}
check(all(got[k] == [v] for k, v in expect_wraps.items()) and all(not v for k, v in got.items() if k not in expect_wraps),
      "wraps: exactly the 14 documented muscle/surface/range assignments (psoas none)",
      str({k: v for k, v in got.items() if v}))
used = {w for v in got.values() for (w, _, _) in v}
check(used == set(surfaces), "every wrap surface is used by a muscle", str(set(surfaces) - used))


# Same-body end points of an ellipsoid wrap range must lie outside the ellipsoid
# (the wrap is skipped otherwise). Known, documented exception: gracilis point 1
# (normalised radius 0.99927, as printed in the seed).
def rot_xyz(deg):
    a, b, c = (math.radians(x) for x in deg)
    def mul(A, B):
        return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    Rx = [[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]]
    Ry = [[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]]
    Rz = [[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]]
    return mul(mul(Rx, Ry), Rz)


def wrap_end_points_local(kind):
    """(muscle, point index, surface name, surface, point in the surface's frame)
    for every path point of a wrap range of `kind` on the surface's own body."""
    for m in muscles:
        for w in m.get("wraps", []):
            s = surfaces.get(w["surface"])
            if s is None or s["kind"] != kind:
                continue
            R = rot_xyz(s.get("rotation_xyz_deg", [0, 0, 0]))
            last = len(m["path"]) - 1 if w.get("to_point", -1) == -1 else w["to_point"]
            for i in range(w.get("from_point", 0), last + 1):
                p = m["path"][i]
                if p["body"] != s["body"]:
                    continue
                d = [x - y for x, y in zip(p["point_m"], s["translation_m"])]
                yield m, i, w["surface"], s, [sum(R[k][j] * d[k] for k in range(3)) for j in range(3)]  # R^T d


known_inside = {("gracilis", 1)}
for m, i, name, s, loc in wrap_end_points_local("Ellipsoid"):
    rho = math.sqrt(sum((loc[j] / s["radii_m"][j]) ** 2 for j in range(3)))
    if (m["name"], i) in known_inside:
        check(0.999 < rho < 1.0, "%s point %d is the documented seed point 0.07%% inside %s (rho %.5f)" % (m["name"], i, name, rho))
    else:
        check(rho > 1.0, "%s point %d outside %s (rho %.4f)" % (m["name"], i, name, rho))

# Same-body end points of a cylinder wrap range must lie outside the cylinder
# (distance from its axis, the local z, above the radius; skipped otherwise).
for m, i, name, s, loc in wrap_end_points_local("Cylinder"):
    rho = math.hypot(loc[0], loc[1])
    check(rho > s["radius_m"], "%s point %d outside %s (%.4f m from its axis, radius %.4f)" % (m["name"], i, name, rho, s["radius_m"]))

# Psoas: documented reason for no wrap -- its brim point is inside the iliacus ellipsoid
il = surfaces.get("iliacus_ellipsoid")
if il and "psoas" in by_name:
    p = by_name["psoas"]["path"][1]["point_m"]
    rho = math.sqrt(sum(((p[j] - il["translation_m"][j]) / il["radii_m"][j]) ** 2 for j in range(3)))
    check(rho < 1.0, "psoas point 1 is inside the iliacus ellipsoid (rho %.3f), hence no psoas wrap" % rho)

# --- knee pieces identical to knee.toml
kl = {l["name"]: l for l in knee.get("ligaments", [])}
ll = {l["name"]: l for l in model.get("ligaments", [])}
check(set(kl) == set(ll) and len(ll) == 19, "the 19 ligament bundles of knee.toml", str(sorted(set(kl) ^ set(ll))))
for nm, k in kl.items():
    l = ll.get(nm)
    if l is None:
        continue
    if nm == "ITB":
        same = l["insertion"] == k["insertion"] and all(l.get(f) == k.get(f) for f in ("stiffness_N", "reference_strain", "wrap"))
        check(same, "ITB insertion/stiffness/reference strain as knee.toml")
        check(l["origin"]["body"] == "pelvis" and vclose(l["origin"]["point_m"], [-0.055, 0.0475, 0.125], 1e-12),
              "ITB origin pelvis (-0.055, 0.0475, 0.125)")
        hip = joints["hip"]["location_in_parent_m"]
        check(vclose([a - b for a, b in zip(l["origin"]["point_m"], hip)], k["origin"]["point_m"], 1e-4),
              "ITB pelvis origin = knee.toml's femur-frame origin at a neutral hip")
        continue
    check(all(l.get(f) == k.get(f) for f in ("origin", "insertion", "stiffness_N", "reference_strain", "wrap", "toe_region_strain", "damping_Ns_per_m")),
          "ligament %s identical to knee.toml" % nm)
check(model.get("wrap_spheres") == knee.get("wrap_spheres"), "wrap spheres identical to knee.toml")
check(model.get("ligament_defaults") == knee.get("ligament_defaults"), "ligament_defaults identical to knee.toml")
kj = {j["name"]: j for j in knee.get("joints", [])}
for jn in ("tibiofemoral", "patellofemoral"):
    a, b = dict(joints.get(jn, {})), dict(kj.get(jn, {}))
    pa, pb = a.pop("path_file", None), b.pop("path_file", None)
    # The gait limb adds the secondary translations' damping (our addition; it
    # changes no static equilibrium, so Chapter 3's knee keeps the seed's none).
    if jn == "tibiofemoral":
        check(a.pop("secondary_translation_damping_Ns_per_m", None) == 500.0 and
              "secondary_translation_damping_Ns_per_m" not in b,
              "tibiofemoral: lower_limb.toml damps the secondary translations (500 N s/m), knee.toml does not")
    check(a == b and (pa is None or pa == "../knee/" + pb), "%s joint identical to knee.toml (path_file via ../knee/)" % jn, "%s vs %s" % (a, b))
kc = next((c for c in knee.get("wrap_cylinders", []) if c["name"] == "vastii_cylinder"), None)
check(kc is not None and all(vc.get(f) == kc.get(f) for f in ("body", "rotation_xyz_deg", "translation_m", "radius_m", "quadrant")),
      "vastii_cylinder identical to knee.toml's")
if "contact" in knee:
    check(model.get("contact") is not None, "knee.toml has a [contact] block: lower_limb.toml must have it too")
else:
    with open(MODEL, encoding="utf-8") as f:
        check("# CONTACT: same as knee.toml" in f.read(), "contact placeholder comment present (knee.toml has no [contact] yet)")
check(vclose(model.get("gravity_m_per_s2", [0, -9.80665, 0]), [0, -9.80665, 0]), "gravity -9.80665 m/s^2 along -y")

# --- only fields the model-file reader accepts (knee_plugin/src/ModelFile.cpp)
allowed = {
    None: {"name", "gravity_m_per_s2", "bodies", "joints", "wrap_spheres", "ligament_defaults", "ligaments",
           "contact", "wrap_cylinders", "wrap_ellipsoids", "muscle_defaults", "muscles", "note"},
    "bodies": {"name", "mass_kg", "mass_center_m", "inertia_kg_m2", "note"},
    "joints": {"name", "type", "parent", "child", "location_in_parent_m", "default_translation_m",
               "default_coordinate_m", "path_file", "axis", "default_rotations_deg", "coordinate_names",
               "patellar_tendon", "range_deg", "range_m", "note", "secondary_translation_damping_Ns_per_m",
               "secondary_rotation_damping_Nms_per_rad"},
    "wrap_spheres": {"name", "body", "center_m", "radius_m", "note"},
    "ligaments": {"name", "origin", "insertion", "stiffness_N", "reference_strain", "toe_region_strain",
                  "damping_Ns_per_m", "wrap", "note"},
    "wrap_cylinders": {"name", "body", "rotation_xyz_deg", "translation_m", "radius_m", "quadrant", "note"},
    "wrap_ellipsoids": {"name", "body", "rotation_xyz_deg", "translation_m", "radii_m", "note"},
    "muscles": {"name", "max_isometric_force_N", "optimal_fiber_length_m", "tendon_slack_length_m", "pennation_deg",
                "passive_strain_at_one_norm_force", "passive_shape", "active_shape", "tendon_strain_at_one_norm_force",
                "activation_time_constant_s", "deactivation_time_constant_s", "max_contraction_velocity_opt_per_s",
                "max_lengthening_force", "force_velocity_shape", "minimum_activation", "default_activation",
                "path", "wraps", "note"},
}
bad = sorted(set(model) - allowed[None])
for tab, keys in allowed.items():
    if tab is None:
        continue
    for item in model.get(tab, []):
        bad += ["%s.%s.%s" % (tab, item.get("name"), k) for k in set(item) - keys]
for m in muscles:
    bad += ["muscles.%s.path.%s" % (m["name"], k) for p in m["path"] for k in set(p) - {"body", "point_m"}]
    bad += ["muscles.%s.wraps.%s" % (m["name"], k) for w in m.get("wraps", []) for k in set(w) - {"surface", "from_point", "to_point"}]
check(not bad, "only fields the model-file reader accepts", str(bad))

# --- ACL-deficient variant
check(acld.get("base") == "lower_limb.toml", "ACL-deficient file bases on lower_limb.toml")
check(sorted(acld.get("remove_ligaments", [])) == ["aACL", "pACL"], "ACL-deficient file removes aACL and pACL")
check(all(x in ll for x in acld.get("remove_ligaments", [])), "removed bundles exist in the base")
check(isinstance(acld.get("name"), str) and acld["name"], "ACL-deficient file has a name")
check(set(acld) <= {"base", "name", "remove_ligaments", "ligament_overrides", "note"}, "ACL-deficient file uses only derived-file fields")

print("%d checks, %d failed (seed: %s)" % (checks, failures, seed_path))
sys.exit(1 if failures else 0)
