// Tests of CartilageContact (seed Eq 4 elastic foundation, triangle centroids
// against bounded tibial plateau planes). Expected values are computed by hand
// here from the geometry, not from the code under test.
#include "kneesim/CartilageContact.h"
#include "kneesim/InputError.h"
#include "kneesim/TriangleMesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

using namespace kneesim;
using namespace SimTK;
namespace fs = std::filesystem;

namespace {

// Eq 4 factor for the seed's cartilage, written out independently.
const double kE = 5e6, kNu = 0.45, kH = 0.006;
const double kPerArea = kE * (1 - kNu) / ((1 + kNu) * (1 - 2 * kNu) * kH);

// Square patch [xc-L, xc+L] x [zc-L, zc+L] at height y in the mesh frame, N x N
// cells, two triangles each; normals -y (facing a plane below) unless faceUp.
TriangleMesh flatPatch(double xc, double zc, double L, int N, double y = 0, bool faceUp = false) {
    TriangleMesh m;
    auto id = [&](int i, int j) { return i * (N + 1) + j; };
    for (int i = 0; i <= N; ++i)
        for (int j = 0; j <= N; ++j) m.vertices.emplace_back(xc - L + 2 * L * i / N, y, zc - L + 2 * L * j / N);
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            // (x, z) right-handed: (+x) x (+z) = -y.
            std::array<int, 3> a{id(i, j), id(i + 1, j), id(i, j + 1)};
            std::array<int, 3> b{id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
            if (faceUp) {
                std::swap(a[1], a[2]);
                std::swap(b[1], b[2]);
            }
            m.triangles.push_back(a);
            m.triangles.push_back(b);
        }
    return m;
}

void append(TriangleMesh& to, const TriangleMesh& from) {
    const int base = to.getNumVertices();
    to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
    for (auto t : from.triangles) to.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// Spherical cap (centre C, radius R, polar half-angle alpha) around the -y pole,
// outward normals.
TriangleMesh sphericalCap(const Vec3& C, double R, double alpha, int rings, int segs) {
    TriangleMesh m;
    m.vertices.push_back(C + Vec3(0, -R, 0));
    for (int r = 1; r <= rings; ++r)
        for (int s = 0; s < segs; ++s) {
            const double th = alpha * r / rings, ph = 2 * Pi * s / segs;
            m.vertices.push_back(C + R * Vec3(std::sin(th) * std::cos(ph), -std::cos(th), std::sin(th) * std::sin(ph)));
        }
    auto v = [&](int r, int s) { return r == 0 ? 0 : 1 + (r - 1) * segs + (s % segs); };
    for (int s = 0; s < segs; ++s) m.triangles.push_back({v(0, 0), v(1, s), v(1, s + 1)});
    for (int r = 1; r < rings; ++r)
        for (int s = 0; s < segs; ++s) {
            m.triangles.push_back({v(r, s), v(r + 1, s), v(r + 1, s + 1)});
            m.triangles.push_back({v(r, s), v(r + 1, s + 1), v(r, s + 1)});
        }
    for (int t = 0; t < m.getNumTriangles(); ++t)  // orient outward
        if (dot(m.triangleNormal(t), m.triangleCentroid(t) - C) < 0) std::swap(m.triangles[t][1], m.triangles[t][2]);
    return m;
}

ContactPlane plane(const std::string& name, const Vec3& o, double h1, double h2, double maxDepth = 0.01) {
    ContactPlane p;
    p.name = name;
    p.origin_T = o;
    p.normal_T = UnitVec3(0, 1, 0);
    p.axis1_T = UnitVec3(1, 0, 0);
    p.halfLength1_m = h1;
    p.halfLength2_m = h2;
    p.maxDepth_m = maxDepth;
    return p;
}

// Tibia: free body in Ground. Femur: bushing (6 q = 3 body-fixed XYZ angles +
// 3 translations, u = qdot) in the tibia, so q of the femur is the relative pose.
struct Rig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free tibia;
    MobilizedBody::Bushing femur;
    CartilageContact contact;
    State state;

    Rig(const TriangleMesh& mesh, std::vector<ContactPlane> planes, ElasticFoundation ef = {}) {
        Body::Rigid body(MassProperties(1, Vec3(0), UnitInertia(0.01)));
        tibia = MobilizedBody::Free(matter.Ground(), Transform(), body, Transform());
        femur = MobilizedBody::Bushing(tibia, Transform(), body, Transform());
        contact = CartilageContact(forces, matter, femur.getMobilizedBodyIndex(), mesh, tibia.getMobilizedBodyIndex(),
                                   std::move(planes), ef);
        state = system.realizeTopology();
    }
    // X_GT: tibia in Ground; X_TF: femur in tibia.
    void pose(const Transform& X_GT, const Transform& X_TF) {
        tibia.setQToFitTransform(state, X_GT);
        femur.setQToFitTransform(state, X_TF);
        system.realize(state, Stage::Position);
    }
    Vector_<SpatialVec> bodyForces() {
        system.realize(state, Stage::Position);
        Vector_<SpatialVec> F(matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
        Vector_<Vec3> particles(0);
        Vector mobility(state.getNU(), 0.0);
        contact.calcForceContribution(state, F, particles, mobility);
        return F;
    }
};

const Transform kSomeTibiaPose(Rotation(BodyRotationSequence, 0.3, XAxis, -0.7, YAxis, 0.2, ZAxis),
                               Vec3(0.1, -0.4, 0.05));

}  // namespace

TEST(CartilageContact, StiffnessPerAreaIsEq4) {
    EXPECT_NEAR(ElasticFoundation{}.stiffnessPerArea(), kPerArea, 1e-6 * kPerArea);
    EXPECT_NEAR(kPerArea, 3.1609e9, 1e6);  // 5e6*0.55/(1.45*0.1*0.006)
}

TEST(CartilageContact, FlatPatchPressedKnownDepth) {
    const double L = 0.01, x0 = 0.004, z0 = -0.003, d = 0.0004;
    const int N = 20;
    Rig rig(flatPatch(x0, z0, L, N), {plane("medial", Vec3(0), 0.03, 0.03)});
    rig.pose(kSomeTibiaPose, Transform(Vec3(0, -d, 0)));
    const double A = 4 * L * L;
    const double Fexp = A * kE * (1 - kNu) * d / ((1 + kNu) * (1 - 2 * kNu) * kH);
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), Fexp, 1e-9 * Fexp);
    EXPECT_NEAR(rig.contact.getContactArea(rig.state, 0), A, 1e-12);
    EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 0), 2 * N * N);
    EXPECT_NEAR(rig.contact.getMaxPenetration(rig.state, 0), d, 1e-12);
    const Vec3 cop = rig.contact.getCenterOfPressure(rig.state, 0);
    EXPECT_NEAR((cop - Vec3(x0, -d, z0)).norm(), 0, 1e-12) << cop;
    EXPECT_NEAR(rig.contact.getPotentialEnergy(rig.state), 0.5 * Fexp * d, 1e-9 * Fexp * d);
    // Force on the tibia: -F along the plane normal, in Ground.
    const Vec3 nG = kSomeTibiaPose.R() * Vec3(0, 1, 0);
    const SpatialVec onTibia = rig.contact.getForceOnPlaneBody(rig.state, 0);
    EXPECT_NEAR((onTibia[1] + Fexp * nG).norm(), 0, 1e-9 * Fexp);
    const Vec3 copG = kSomeTibiaPose * Vec3(x0, -d, z0);
    EXPECT_NEAR((onTibia[0] - cross(copG - kSomeTibiaPose.p(), -Fexp * nG)).norm(), 0, 1e-9 * Fexp);
    // Per-triangle pressure = E(1-nu)d/((1+nu)(1-2nu)h) everywhere.
    std::vector<double> p;
    rig.contact.calcTrianglePressures(rig.state, p);
    ASSERT_EQ(p.size(), size_t(2 * N * N));
    for (double pi : p) EXPECT_NEAR(pi, kPerArea * d, 1e-6 * kPerArea * d);
}

TEST(CartilageContact, TiltedPatchShiftsCopTowardDeeperSide) {
    // Patch rotated by theta about z: depth d = d0 - x sin(theta), deeper at -x.
    // COP_x = cos(theta) * (integral of x d dA) / (integral of d dA)
    //       = -cos(theta) sin(theta) L^2 / (3 d0) for the square [-L, L]^2.
    const double L = 0.02, d0 = 0.0005, th = 0.01;
    const int N = 40;
    Rig rig(flatPatch(0, 0, L, N), {plane("lateral", Vec3(0), 0.05, 0.05)});
    rig.pose(Transform(), Transform(Rotation(th, ZAxis), Vec3(0, -d0, 0)));
    const double A = 4 * L * L;
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), kPerArea * A * d0, 1e-9 * kPerArea * A * d0);
    const double copx = -std::cos(th) * std::sin(th) * L * L / (3 * d0);
    const Vec3 cop = rig.contact.getCenterOfPressure(rig.state, 0);
    EXPECT_NEAR(cop[0], copx, 1e-3 * std::abs(copx)) << cop;  // discretisation ~ (cell/L)^2
    // z: within each cell the two centroids sit at (+-h/6, +-h/6) from the cell
    // centre, so x and z offsets are correlated and the depth weighting moves the
    // COP by -sin(theta) (h/6)^2 / d0 along z (h = cell size).
    const double h = 2 * L / N;
    EXPECT_NEAR(cop[2], -std::sin(th) * (h / 6) * (h / 6) / d0, 1e-12);
    EXPECT_LT(cop[0], -0.002);
}

TEST(CartilageContact, MedialAndLateralPlanesEachGetTheirOwnForce) {
    const double L = 0.01, d = 0.0003, raise = 0.0002;
    const int N = 10;
    TriangleMesh mesh = flatPatch(0, -0.02, L, N);
    append(mesh, flatPatch(0, 0.02, L, N));
    Rig rig(mesh,
            {plane("medial", Vec3(0, 0, -0.02), 0.015, 0.015), plane("lateral", Vec3(0, raise, 0.02), 0.015, 0.015)});
    rig.pose(kSomeTibiaPose, Transform(Vec3(0, -d, 0)));
    const double A = 4 * L * L;
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), kPerArea * A * d, 1e-9 * kPerArea * A * d);
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 1), kPerArea * A * (d + raise), 1e-9 * kPerArea * A);
    EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 0), 2 * N * N);
    EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 1), 2 * N * N);
    EXPECT_NEAR((rig.contact.getCenterOfPressure(rig.state, 0) - Vec3(0, -d, -0.02)).norm(), 0, 1e-12);
    EXPECT_NEAR((rig.contact.getCenterOfPressure(rig.state, 1) - Vec3(0, -d, 0.02)).norm(), 0, 1e-12);
    EXPECT_EQ(rig.contact.getPlane(1).name, "lateral");
    EXPECT_EQ(rig.contact.getNumPlanes(), 2);
    EXPECT_EQ(rig.contact.getNumTriangles(), 4 * N * N);
}

TEST(CartilageContact, TrianglesOutsideTheRectangleDoNotCount) {
    // Patch [-0.02, 0.02]^2 in 1 mm cells; rectangle half length 0.01 along x:
    // exactly the 20 middle columns of 40 count.
    const double L = 0.02, d = 0.0005;
    const int N = 40;
    Rig rig(flatPatch(0, 0, L, N), {plane("p", Vec3(0), 0.01, 0.05)});
    rig.pose(Transform(), Transform(Vec3(0, -d, 0)));
    EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 0), 2 * 20 * N);
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), kPerArea * (0.02 * 0.04) * d,
                1e-9 * kPerArea * 0.02 * 0.04 * d);
    // Entirely outside: nothing, and the COP is NaN.
    Rig far(flatPatch(0.1, 0, L, 4), {plane("p", Vec3(0), 0.01, 0.05)});
    far.pose(Transform(), Transform(Vec3(0, -d, 0)));
    EXPECT_EQ(far.contact.getNormalForce(far.state, 0), 0.0);
    EXPECT_EQ(far.contact.getNumTrianglesInContact(far.state, 0), 0);
    EXPECT_TRUE(isNaN(far.contact.getCenterOfPressure(far.state, 0)[0]));
    EXPECT_EQ(far.contact.getForceOnPlaneBody(far.state, 0)[1], Vec3(0));
}

TEST(CartilageContact, TrianglesBeyondMaxDepthDoNotCount) {
    const double L = 0.01;
    const int N = 10;
    Rig rig(flatPatch(0, 0, L, N), {plane("p", Vec3(0), 0.02, 0.02, /*maxDepth*/ 0.0004)});
    rig.pose(Transform(), Transform(Vec3(0, -0.0005, 0)));
    EXPECT_EQ(rig.contact.getNormalForce(rig.state, 0), 0.0);
    rig.pose(Transform(), Transform(Vec3(0, -0.0003, 0)));
    EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), kPerArea * 4 * L * L * 0.0003, 1e-3);
    // Above the plane (negative depth): nothing.
    rig.pose(Transform(), Transform(Vec3(0, +0.0001, 0)));
    EXPECT_EQ(rig.contact.getNormalForce(rig.state, 0), 0.0);
}

TEST(CartilageContact, TrianglesFacingAwayDoNotCount) {
    const double L = 0.01, d = 0.003;
    const int N = 10;
    {  // reversed winding: faces +y, away from the plane
        Rig rig(flatPatch(0, 0, L, N, 0, /*faceUp*/ true), {plane("p", Vec3(0), 0.02, 0.02)});
        rig.pose(Transform(), Transform(Vec3(0, -d, 0)));
        EXPECT_EQ(rig.contact.getNormalForce(rig.state, 0), 0.0);
        EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 0), 0);
    }
    {  // closed layer: articular face (y = 0, down) + bone-side face (y = 2 mm, up);
        // both centroids penetrate (3 mm and 1 mm), only the articular face counts.
        TriangleMesh layer = flatPatch(0, 0, L, N);
        append(layer, flatPatch(0, 0, L, N, 0.002, true));
        Rig rig(layer, {plane("p", Vec3(0), 0.02, 0.02)});
        rig.pose(Transform(), Transform(Vec3(0, -d, 0)));
        EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, 0), 2 * N * N);
        EXPECT_NEAR(rig.contact.getNormalForce(rig.state, 0), kPerArea * 4 * L * L * d,
                    1e-6 * kPerArea * 4 * L * L * d);
    }
}

TEST(CartilageContact, ForceIsMinusGradientOfPotentialEnergy) {
    // Two condyle-like caps on two planes, femur tilted and shifted; the
    // generalized forces J^T F (femur bushing: u = qdot) equal -dPE/dq by
    // central differences; the tibia's generalized forces vanish (internal force:
    // moving the tibia carries the femur with it).
    TriangleMesh mesh = sphericalCap(Vec3(0, 0.03, -0.022), 0.03, 0.6, 20, 48);
    append(mesh, sphericalCap(Vec3(0, 0.03, 0.022), 0.03, 0.6, 20, 48));
    Rig rig(mesh, {plane("medial", Vec3(0, 0, -0.022), 0.03, 0.02), plane("lateral", Vec3(0, 0, 0.022), 0.03, 0.02)});
    rig.pose(kSomeTibiaPose, Transform(Rotation(BodyRotationSequence, 0.02, XAxis, 0.05, YAxis, -0.03, ZAxis),
                                       Vec3(0.001, -0.0012, 0.0005)));
    ASSERT_GT(rig.contact.getNormalForce(rig.state, 0), 50);
    ASSERT_GT(rig.contact.getNormalForce(rig.state, 1), 50);

    const Vector_<SpatialVec> F = rig.bodyForces();
    Vector f;
    rig.matter.multiplyBySystemJacobianTranspose(rig.state, F, f);
    const int u0 = rig.femur.getFirstUIndex(rig.state), q0 = rig.femur.getFirstQIndex(rig.state);
    const Vector q = rig.state.getQ();
    const double h = 1e-7;
    double scale = 0;
    for (int i = 0; i < 6; ++i) scale = std::max(scale, std::abs(f[u0 + i]));
    for (int i = 0; i < 6; ++i) {
        auto pe = [&](double dq) {
            Vector qq = q;
            qq[q0 + i] += dq;
            rig.state.updQ() = qq;
            rig.system.realize(rig.state, Stage::Position);
            return rig.contact.getPotentialEnergy(rig.state);
        };
        const double dPE = (pe(h) - pe(-h)) / (2 * h);
        EXPECT_NEAR(f[u0 + i], -dPE, 1e-5 * scale) << "femur q " << i;
    }
    rig.state.updQ() = q;
    const int ut = rig.tibia.getFirstUIndex(rig.state);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(f[ut + i], 0, 1e-9 * scale) << "tibia u " << i;
}

TEST(CartilageContact, EqualAndOppositeOnTheTwoBodies) {
    TriangleMesh mesh = sphericalCap(Vec3(0, 0.03, -0.022), 0.03, 0.6, 16, 40);
    append(mesh, sphericalCap(Vec3(0, 0.03, 0.022), 0.03, 0.6, 16, 40));
    Rig rig(mesh, {plane("medial", Vec3(0, 0, -0.022), 0.03, 0.02), plane("lateral", Vec3(0, 0, 0.022), 0.03, 0.02)});
    rig.pose(kSomeTibiaPose, Transform(Rotation(0.04, XAxis), Vec3(0.002, -0.0007, 0)));
    const Vector_<SpatialVec> F = rig.bodyForces();
    const SpatialVec Ff = F[rig.femur.getMobilizedBodyIndex()], Ft = F[rig.tibia.getMobilizedBodyIndex()];
    // Body forces are about each body origin: shift the tibia's to the femur origin.
    const Vec3 pf = rig.femur.getBodyOriginLocation(rig.state), pt = rig.tibia.getBodyOriginLocation(rig.state);
    const Vec3 Mt_at_pf = Ft[0] + cross(pt - pf, Ft[1]);
    const double Fmag = Ff[1].norm();
    ASSERT_GT(Fmag, 100);
    EXPECT_NEAR((Ff[1] + Ft[1]).norm(), 0, 1e-12 * Fmag);
    EXPECT_NEAR((Ff[0] + Mt_at_pf).norm(), 0, 1e-12 * Fmag);
    // And the per-plane reports agree with what was applied.
    SpatialVec sum(Vec3(0), Vec3(0));
    for (int p = 0; p < 2; ++p) sum += rig.contact.getForceOnPlaneBody(rig.state, p);
    EXPECT_NEAR((sum[1] - Ft[1]).norm(), 0, 1e-9 * Fmag);
    EXPECT_NEAR((sum[0] - Ft[0]).norm(), 0, 1e-9 * Fmag);
    // Femur pushed along +n (tibia y in Ground).
    EXPECT_GT(dot(Ff[1], kSomeTibiaPose.R() * Vec3(0, 1, 0)), 0.99 * Fmag);
}

TEST(CartilageContact, RejectsBadInput) {
    const TriangleMesh mesh = flatPatch(0, 0, 0.01, 2);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Body::Rigid body(MassProperties(1, Vec3(0), UnitInertia(0.01)));
    MobilizedBody::Free a(matter.Ground(), body), b(matter.Ground(), body);
    auto make = [&](ContactPlane p, MobilizedBodyIndex planeBody) {
        CartilageContact(forces, matter, a.getMobilizedBodyIndex(), mesh, planeBody, {p});
    };
    ContactPlane good = plane("medial", Vec3(0), 0.02, 0.02);
    ContactPlane bad = good;
    bad.halfLength1_m = 0;
    EXPECT_THROW(make(bad, b.getMobilizedBodyIndex()), InputError);
    bad = good;
    bad.axis1_T = bad.normal_T;
    EXPECT_THROW(make(bad, b.getMobilizedBodyIndex()), InputError);
    bad = good;
    bad.maxDepth_m = -1;
    EXPECT_THROW(make(bad, b.getMobilizedBodyIndex()), InputError);
    EXPECT_THROW(make(good, a.getMobilizedBodyIndex()), InputError);  // same body
    try {
        bad = good;
        bad.halfLength2_m = -1;
        make(bad, b.getMobilizedBodyIndex());
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("medial"), std::string::npos) << e.what();
    }
}

TEST(CartilageContact, BvhAndPlainLoopIdenticalOnRealMesh) {
    const fs::path p = fs::path(KNEESIM_REFERENCE_DIR) / "lenhart2015" / "lenhart2015-R-femur-cartilage.stl";
    if (!fs::exists(p))
        GTEST_SKIP() << "reference data absent (" << p
                     << "): clone the project beside ../shared/reference to run this test";
    const TriangleMesh mesh = loadTriangleMesh(p.string());
    // Plateaus under the lowest points of the medial (z < 0) and lateral condyles
    // (measured: y = -0.02304 at z = -0.0214, y = -0.02120 at z = 0.0251), with
    // the seed's slopes (lateral 7 deg posterior / 2 deg lateral; medial 2 / 2).
    ContactPlane med = plane("medial", Vec3(0.005, -0.02304, -0.0214), 0.025, 0.018);
    med.normal_T = UnitVec3(Rotation(BodyRotationSequence, -2 * Pi / 180, XAxis, 2 * Pi / 180, ZAxis) * Vec3(0, 1, 0));
    ContactPlane lat = plane("lateral", Vec3(0.001, -0.02120, 0.0251), 0.025, 0.018);
    lat.normal_T = UnitVec3(Rotation(BodyRotationSequence, 2 * Pi / 180, XAxis, 7 * Pi / 180, ZAxis) * Vec3(0, 1, 0));
    Rig rig(mesh, {med, lat});
    const Transform poses[] = {
        Transform(Vec3(0, -0.0003, 0)),
        Transform(Vec3(0.001, -0.0008, -0.001)),
        Transform(Rotation(BodyRotationSequence, 0.03, XAxis, -0.05, YAxis, 0.1, ZAxis), Vec3(0.002, -0.001, 0)),
        Transform(Rotation(BodyRotationSequence, 0.0, XAxis, 0.0, YAxis, -0.3, ZAxis), Vec3(0.0, 0.002, 0)),
        Transform(Rotation(BodyRotationSequence, -0.05, XAxis, 0.1, YAxis, -0.6, ZAxis), Vec3(-0.004, 0.004, 0.002)),
    };
    int contactsSeen = 0;
    for (const Transform& X_TF : poses) {
        rig.pose(kSomeTibiaPose, X_TF);
        rig.contact.setUseBVH(false);
        rig.state.invalidateAllCacheAtOrAbove(Stage::Position);
        const Vector_<SpatialVec> Fplain = rig.bodyForces();
        double f[2], a[2], pe = rig.contact.getPotentialEnergy(rig.state);
        int n[2];
        Vec3 cop[2];
        std::vector<double> pPlain, pBvh;
        rig.contact.calcTrianglePressures(rig.state, pPlain);
        for (int k = 0; k < 2; ++k) {
            f[k] = rig.contact.getNormalForce(rig.state, k);
            a[k] = rig.contact.getContactArea(rig.state, k);
            n[k] = rig.contact.getNumTrianglesInContact(rig.state, k);
            cop[k] = rig.contact.getCenterOfPressure(rig.state, k);
            contactsSeen += n[k] > 0;
        }
        rig.contact.setUseBVH(true);
        rig.state.invalidateAllCacheAtOrAbove(Stage::Position);
        const Vector_<SpatialVec> Fbvh = rig.bodyForces();
        rig.contact.calcTrianglePressures(rig.state, pBvh);
        EXPECT_EQ(rig.contact.getPotentialEnergy(rig.state), pe);
        for (int k = 0; k < 2; ++k) {
            EXPECT_EQ(rig.contact.getNormalForce(rig.state, k), f[k]);
            EXPECT_EQ(rig.contact.getContactArea(rig.state, k), a[k]);
            EXPECT_EQ(rig.contact.getNumTrianglesInContact(rig.state, k), n[k]);
            const Vec3 c = rig.contact.getCenterOfPressure(rig.state, k);
            if (n[k] > 0)
                EXPECT_EQ(c, cop[k]);
            else
                EXPECT_TRUE(isNaN(c[0]));
        }
        for (int b = 0; b < Fplain.size(); ++b) EXPECT_EQ(Fbvh[b], Fplain[b]);
        EXPECT_EQ(pBvh, pPlain);
    }
    EXPECT_GE(contactsSeen, 8);  // both plateaus loaded in (nearly) every pose
}

// Continuity in q: one triangle stepped through the plane and
// then slid across the rectangle's edge in 0.1 um steps. Expected values by hand
// from the depth law and the taper (CartilageContact.h): with onset depth delta,
// F = k d^2 / (2 delta) below delta and k (d - delta / 2) beyond; with delta = 0
// a fully penetrating interior triangle carries exactly Eq 4's k d. Across the
// edge band b the force falls as a C1 smoothstep, so no step between samples
// exceeds the largest slope, 1.5 k d / b, times the step. The seed's hard edge
// (b = 0) makes the force jump by the whole k d: what the band is for.
namespace {

// One triangle, centroid at (x, 0, 0) in the femur frame, normal -y, area a^2/2.
TriangleMesh oneTriangle(double x, double a) {
    TriangleMesh m;
    m.vertices = {Vec3(x - a / 3, 0, -a / 3), Vec3(x + 2 * a / 3, 0, -a / 3), Vec3(x - a / 3, 0, 2 * a / 3)};
    m.triangles = {{0, 1, 2}};  // (+x) x (+z) = -y
    return m;
}

}  // namespace

TEST(CartilageContact, ForceContinuousAsATriangleEntersThePlane) {
    const double a = 0.001, k = 0.5 * a * a * kPerArea, h = 1e-7;
    for (double delta : {0.0, 2e-5}) {
        ContactPlane p = plane("lateral", Vec3(0), 0.02, 0.02);
        p.onsetDepth_m = delta;
        p.edgeBand_m = 0.003;
        Rig rig(oneTriangle(0.0, a), {p});
        double last = 0, worstStep = 0;
        for (int i = -500; i <= 1000; ++i) {  // depth -50 .. +100 um
            const double d = i * h;
            rig.pose(kSomeTibiaPose, Transform(Vec3(0, -d, 0)));
            const double F = rig.contact.getNormalForce(rig.state, 0);
            const double expected = d <= 0 ? 0 : (d < delta ? k * d * d / (2 * delta) : k * (d - delta / 2));
            ASSERT_NEAR(F, expected, 1e-9 * k * 1e-4) << "delta " << delta << ", d " << d;
            if (i > -500) worstStep = std::max(worstStep, std::abs(F - last));
            last = F;
        }
        EXPECT_LE(worstStep, k * h * (1 + 1e-6)) << "delta " << delta;  // slope never above Eq 4's k
    }
}

TEST(CartilageContact, ForceContinuousAsATriangleCrossesThePlateauEdge) {
    const double a = 0.001, k = 0.5 * a * a * kPerArea, d = 5e-4, h1 = 0.02, h = 1e-7;
    for (double band : {0.003, 0.0}) {
        ContactPlane p = plane("lateral", Vec3(0), h1, 0.02);
        p.edgeBand_m = band;
        Rig rig(oneTriangle(0.0, a), {p});
        double last = 0, worstStep = 0;
        const int n = int(std::lround((band + 0.001) / h));
        for (int i = 0; i <= n; ++i) {  // centroid from u = h1 - band - 0.5 mm to h1 + 0.5 mm
            const double u = h1 - band - 0.0005 + i * h;
            rig.pose(kSomeTibiaPose, Transform(Vec3(u, -d, 0)));
            const double F = rig.contact.getNormalForce(rig.state, 0);
            const double x = std::clamp((h1 - u) / std::max(band, 1e-300), 0.0, 1.0);
            const double w = band > 0 ? x * x * (3 - 2 * x) : (u <= h1 ? 1.0 : 0.0);
            ASSERT_NEAR(F, k * d * w, 1e-9 * k * d) << "band " << band << ", u " << u;
            if (i > 0) worstStep = std::max(worstStep, std::abs(F - last));
            last = F;
        }
        if (band > 0)
            EXPECT_LE(worstStep, 1.5 * k * d / band * h * (1 + 1e-6));
        else
            EXPECT_NEAR(worstStep, k * d, 1e-9 * k * d);  // the seed's hard edge: a jump of k d
    }
}
