// The tibial eminence: two more bounded contact planes of the
// elastic-foundation contact (seed Eq 4), the medial face of the medial tibial
// spine and the lateral face of the lateral spine, in the gait model
// (models/lower_limb/lower_limb.toml; design and sources in
// models/knee/EMINENCE.md). Checked here as physics:
//  - Eq 4 for an analytic case: a flat patch parallel to the inclined face at a
//    known depth carries k A (d - onset/2), along the face's normal;
//  - silent along the Chapter 3 passive flexion path (laxity rig, knee_eminence.toml)
//    and, at the rig's zero-load neutral (the condyles resting on their plateaus)
//    at 0 and 25 deg, for tibial shifts of up to 3 mm either way;
//  - beyond the stated clearance (a 6 mm tibial shift from the design neutral,
//    EMINENCE.md) a medial tibia is pushed laterally, and a lateral one medially,
//    by a force that grows with the shift;
//  - the two model files that carry the eminence carry the same planes, and the
//    variant keys that add and remove planes work and refuse bad names.
// Expected values are worked out here from the geometry, not by the code.
#include "kneesim/CartilageContact.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/QuasiStaticPassiveFlexion.h"
#include "kneesim/ModelFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace kneesim;
using namespace SimTK;
namespace fs = std::filesystem;

namespace {

const std::string kLowerLimb = std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml";
const std::string kKneeEminence = std::string(KNEESIM_MODEL_DIR) + "/knee/knee_eminence.toml";
const double kClearance_m = 0.006;  // EMINENCE.md: first contact of the condyle's inner edge

int planeIndex(const CartilageContact& c, const std::string& name) {
    for (int p = 0; p < c.getNumPlanes(); ++p)
        if (c.getPlane(p).name == name) return p;
    return -1;
}

// Square patch [-L, L]^2 in the x-z plane of its body, normals -y, N x N cells.
TriangleMesh flatPatch(double L, int N) {
    TriangleMesh m;
    auto id = [&](int i, int j) { return i * (N + 1) + j; };
    for (int i = 0; i <= N; ++i)
        for (int j = 0; j <= N; ++j) m.vertices.emplace_back(-L + 2 * L * i / N, 0.0, -L + 2 * L * j / N);
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
            m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

// The Chapter 3 knee with the eminence (knee_eminence.toml) in the laxity rig
// (models/studies/laxity.toml: gravity off, muscles at their floor), at its
// zero-load neutral: the condyles resting on their plateaus.
struct RestingKnee {
    LaxityStudy study = loadLaxityStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml");
    LaxityRig rig{prepareLaxitySpec(loadModelSpec(kKneeEminence), study.conditions, "test")};
    const KneeModel& model = rig.model();
    const CartilageContact& contact = *model.contact();
    int med = planeIndex(contact, "eminence_medial"), lat = planeIndex(contact, "eminence_lateral");
    State neutral, s;
    double neutralTz_m = 0;
    double defaultTz_m = 0;  // the design neutral (default_translation_m)
    explicit RestingKnee(double flexion_deg) {
        const KneeModel::Coordinate& tz = model.findCoordinate("knee_tz");
        defaultTz_m = model.coordinateValue(model.system().getDefaultState(), tz);
        neutral = model.system().getDefaultState();
        const EquilibriumResult eq = rig.solveNeutral(neutral, flexion_deg, study.options);
        EXPECT_TRUE(eq.converged) << flexion_deg << " deg";
        neutralTz_m = model.coordinateValue(neutral, tz);
        s = neutral;
    }
    // The tibia moved laterally (+) or medially (-) from the neutral, nothing else.
    void shift(double dz_m) {
        s = neutral;
        const KneeModel::Coordinate& tz = model.findCoordinate("knee_tz");
        s.updQ()[model.qIndex(s, tz)] = (neutralTz_m + dz_m) * tz.sign;
        model.system().realize(s, Stage::Position);
    }
    // Force of one plane on the tibia, in the tibia frame (N).
    Vec3 onTibia_T(int p) const {
        const MobilizedBody& tibia = model.body(model.tibiaBodyName());
        return tibia.getBodyRotation(s).transpose() * contact.getForceOnPlaneBody(s, p)[1];
    }
};

}  // namespace

TEST(TibialEminence, FlatPatchOnTheInclinedFaceCarriesEq4) {
    const ModelSpec spec = loadModelSpec(kLowerLimb);
    const ContactPlane* face = spec.contact.findPlane("eminence_medial");
    ASSERT_NE(face, nullptr);
    // The face is inclined: its normal has a medial component (it pushes the femur medially).
    ASSERT_LT(face->normal_T[2], -0.3);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Body::Rigid body(MassProperties(1, Vec3(0), UnitInertia(0.01)));
    MobilizedBody::Free tibia(matter.Ground(), Transform(), body, Transform());
    MobilizedBody::Bushing femur(tibia, Transform(), body, Transform());
    const double L = 0.002;  // inside the face's rectangle and clear of its edge band
    ASSERT_LT(L, face->halfLength2_m - face->edgeBand_m);
    CartilageContact contact(forces, matter, femur.getMobilizedBodyIndex(), flatPatch(L, 8),
                             tibia.getMobilizedBodyIndex(), {*face}, spec.contact.foundation);
    State s = system.realizeTopology();
    // Patch normal -y turned onto -n: a rotation about x taking +y to n.
    const Vec3 n = face->normal_T;
    const Rotation R(std::atan2(n[2], n[1]), XAxis);
    ASSERT_NEAR((R * Vec3(0, 1, 0) - n).norm(), 0, 1e-12);
    const double E = spec.contact.foundation.youngsModulus_Pa, nu = spec.contact.foundation.poissonRatio,
                 h = spec.contact.foundation.combinedThickness_m;
    const double kPerArea = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * h);  // Eq 4, per unit area
    for (double d : {-0.0002, 0.0002, 0.0005, 0.001}) {
        femur.setQToFitTransform(s, Transform(R, face->origin_T - d * n));
        system.realize(s, Stage::Position);
        const double want = d > 0 ? kPerArea * (2 * L) * (2 * L) * (d - 0.5 * face->onsetDepth_m) : 0.0;
        EXPECT_NEAR(contact.getNormalForce(s, 0), want, 1e-9 * kPerArea * 4 * L * L) << "depth " << d;
        const Vec3 F = contact.getForceOnMeshBody(s, 0)[1];
        EXPECT_NEAR((F - want * n).norm(), 0, 1e-6 * (want + 1)) << "depth " << d;
    }
}

TEST(TibialEminence, SilentAlongTheChapter3PassiveFlexionPath) {
    const LaxityStudy study = loadLaxityStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml");
    const LaxityRig rig(prepareLaxitySpec(loadModelSpec(kKneeEminence), study.conditions, "test"));
    const PassiveFlexionResult r = runPassiveFlexionPath(rig, study.options);  // as kneesim-laxity runs it
    ASSERT_TRUE(r.ok) << r.failure;
    const std::vector<double>& flex = r.table.column("knee_flexion_deg");
    const std::vector<double>& lat = r.table.column("contact_lateral_force_N");
    const std::vector<double>& med = r.table.column("contact_medial_force_N");
    const std::vector<double>& eMed = r.table.column("contact_eminence_medial_force_N");
    const std::vector<double>& eLat = r.table.column("contact_eminence_lateral_force_N");
    ASSERT_GT(flex.size(), 10u);
    for (size_t i = 0; i < flex.size(); ++i) {
        // Both plateaus carry the passive knee (>= 40 N each along this path,
        // EMINENCE.md); the eminence at most grazes: under 1 % of the smaller.
        const double bound = 0.01 * std::min(lat[i], med[i]);
        EXPECT_GT(std::min(lat[i], med[i]), 10.0) << flex[i] << " deg";
        EXPECT_LE(eMed[i], bound) << flex[i] << " deg";
        EXPECT_LE(eLat[i], bound) << flex[i] << " deg";
    }
}

TEST(TibialEminence, SilentAtTheNeutralAndForSmallShifts) {
    for (double flex : {0.0, 25.0}) {
        RestingKnee k(flex);
        ASSERT_GE(k.med, 0);
        ASSERT_GE(k.lat, 0);
        std::printf("%4.0f deg: neutral knee_tz %.2f mm (design neutral %.2f)\n", flex, 1e3 * k.neutralTz_m,
                    1e3 * k.defaultTz_m);
        // At the neutral at most a graze (measured: none at 0 deg, one lateral-face
        // triangle at 25 deg, where the neutral is internally rotated).
        k.shift(0);
        const double plateaus = k.contact.getNormalForce(k.s, planeIndex(k.contact, "lateral")) +
                                k.contact.getNormalForce(k.s, planeIndex(k.contact, "medial"));
        EXPECT_LT(k.contact.getNormalForce(k.s, k.med) + k.contact.getNormalForce(k.s, k.lat), 0.01 * plateaus)
            << flex << " deg";
        // A medial tibia: nothing for 3 mm at either angle.
        for (double dz : {-0.003, -0.0015}) {
            k.shift(dz);
            EXPECT_EQ(k.contact.getNumTrianglesInContact(k.s, k.med), 0) << flex << " deg, shift " << dz;
        }
    }
    // At full extension, nothing for 3 mm either way.
    RestingKnee k(0);
    for (double dz : {-0.003, -0.0015, 0.0, 0.0015, 0.003}) {
        k.shift(dz);
        EXPECT_EQ(k.contact.getNumTrianglesInContact(k.s, k.med), 0) << "shift " << dz;
        EXPECT_EQ(k.contact.getNumTrianglesInContact(k.s, k.lat), 0) << "shift " << dz;
    }
}

TEST(TibialEminence, RestrainsAMedialTibiaBeyondTheClearance) {
    // Full extension: contact from the stated clearance on, growing with the
    // shift, along the face's normal (sin 30 deg of it pushes the tibia laterally).
    {
        RestingKnee k(0);
        const double toDesign = k.neutralTz_m - k.defaultTz_m;  // < 0: the neutral is already medial
        double last = 0;
        for (double beyond : {0.001, 0.002, 0.003}) {
            k.shift(-(kClearance_m + beyond) - toDesign);  // medial, from the design neutral
            const double F = k.contact.getNormalForce(k.s, k.med);
            const Vec3 onTibia = k.onTibia_T(k.med);
            std::printf(
                "   0 deg, medial tibia %.0f mm from the design neutral: medial face %.1f N (on the tibia: "
                "lateral %.1f N, distal %.1f N)\n",
                1e3 * (kClearance_m + beyond), F, onTibia[2], -onTibia[1]);
            EXPECT_GT(F, last) << beyond << " m beyond";
            EXPECT_NEAR(onTibia[2], 0.5 * F, 0.05 * F) << "pushes the tibia laterally";
            last = F;
        }
        // A restraint, not a touch: 3 mm beyond the clearance its lateral push
        // exceeds the plateau ridge's largest lateral push on the femur measured
        // in the failing ACL-deficient gait, (6.6 - 1.6) kN sin 2 deg = 175 N
        // (docs/investigations/acl_deficient_gait.md).
        EXPECT_GT(0.5 * last, 175.0);
    }
    // 25 deg (the slide's flexion in gait): the internally rotated neutral
    // meets the medial face later; it engages within 9 mm and grows.
    {
        RestingKnee k(25);
        const double toDesign = k.neutralTz_m - k.defaultTz_m;
        double last = 0;
        for (double from : {0.009, 0.010}) {
            k.shift(-from - toDesign);
            const double F = k.contact.getNormalForce(k.s, k.med);
            std::printf("  25 deg, medial tibia %.0f mm from the design neutral: medial face %.1f N\n", 1e3 * from, F);
            EXPECT_GT(F, last) << from;
            last = F;
        }
    }
}

TEST(TibialEminence, RestrainsALateralTibiaBeyondTheClearance) {
    RestingKnee k(0);
    k.shift(kClearance_m + 0.003 - (k.neutralTz_m - k.defaultTz_m));
    const double F = k.contact.getNormalForce(k.s, k.lat);
    std::printf("   0 deg, lateral tibia 9 mm from the design neutral: lateral face %.1f N, medial face %.1f N\n", F,
                k.contact.getNormalForce(k.s, k.med));
    EXPECT_GT(F, 0);
    EXPECT_LT(k.onTibia_T(k.lat)[2], 0) << "pushes the tibia medially";
    // The lateral condyle's inner edge, now near the midline, may graze the
    // medial face's tip: measured 2.1 N against the lateral face's force.
    EXPECT_LT(k.contact.getNormalForce(k.s, k.med), 0.05 * F);
}

TEST(TibialEminence, ModelFilesCarryTheSamePlanesAndTheSeedKneeHasNone) {
    const ModelSpec limb = loadModelSpec(kLowerLimb), knee = loadModelSpec(kKneeEminence);
    const ModelSpec seed = loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml");
    EXPECT_EQ(seed.contact.planes.size(), 2u) << "the seed's knee (Chapter 3) is the two plateau planes";
    EXPECT_EQ(knee.contact.planes.size(), 4u);
    for (const char* name : {"eminence_medial", "eminence_lateral"}) {
        const ContactPlane *a = limb.contact.findPlane(name), *b = knee.contact.findPlane(name);
        ASSERT_TRUE(a && b) << name;
        EXPECT_EQ((a->origin_T - b->origin_T).norm(), 0) << name;
        EXPECT_EQ((Vec3(a->normal_T) - Vec3(b->normal_T)).norm(), 0) << name;
        EXPECT_EQ(a->halfLength1_m, b->halfLength1_m);
        EXPECT_EQ(a->halfLength2_m, b->halfLength2_m);
        EXPECT_EQ(a->maxDepth_m, b->maxDepth_m);
        EXPECT_EQ(a->edgeBand_m, b->edgeBand_m);
    }
}

TEST(TibialEminence, VariantFilesAddAndRemovePlanesByName) {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "eminence_variants";
    fs::create_directories(dir);
    auto write = [&](const std::string& file, const std::string& text) {
        std::ofstream(dir / file) << "base = \"" << kKneeEminence << "\"\n" << text;
        return (dir / file).string();
    };
    const ModelSpec two = loadModelSpec(write("two.toml",
                                              "remove_contact_planes = [\"eminence_medial\", "
                                              "\"eminence_lateral\"]\n"));
    EXPECT_EQ(two.contact.planes.size(), 2u);
    EXPECT_TRUE(two.contact.findPlane("medial") && two.contact.findPlane("lateral"));
    auto expectError = [&](const std::string& file, const std::string& text, const std::string& needle) {
        const std::string path = write(file, text);
        try {
            loadModelSpec(path);
            ADD_FAILURE() << file << ": no error";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(path), std::string::npos) << what;
            EXPECT_NE(what.find(needle), std::string::npos) << what;
        }
    };
    expectError("unknown.toml", "remove_contact_planes = [\"spine\"]\n", "unknown contact plane 'spine'");
    expectError("duplicate.toml",
                "[[add_contact_planes]]\nname = \"eminence_medial\"\norigin_m = [0.0, -0.017, -0.004]\n"
                "normal = [0.0, 0.87, -0.5]\nhalf_length_ap_m = 0.01\nhalf_length_ml_m = 0.004\n",
                "duplicate contact plane name 'eminence_medial'");
    expectError("missing.toml", "[[add_contact_planes]]\nname = \"spine\"\nnormal = [0.0, 0.87, -0.5]\n", "origin_m");
    expectError("none_left.toml",
                "remove_contact_planes = [\"eminence_medial\", \"eminence_lateral\", \"medial\", \"lateral\"]\n",
                "no contact plane left");
}
