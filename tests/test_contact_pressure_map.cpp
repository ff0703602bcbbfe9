// Tests of the contact pressure map (ContactPressureMap.h, PressureMaps.h)
// as physics: a flat patch pressed a known depth into a plane
// has the uniform pressure of the seed's Eq 4, p = E (1 - nu) d / ((1 + nu)
// (1 - 2 nu) h), written out here; on a curved, tilted contact with edge taper
// and onset the map integrates (sum of pressure x area, and its first moment)
// to the normal force and centre of pressure the force element reports;
// separated surfaces carry no pressure; a results folder gives maps whose files
// say the same; bad input is an InputError naming what is wrong.
#include "kneesim/ContactPressureMap.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "kneesim/PressureMaps.h"
#include "kneesim/StoTable.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace kneesim;
using namespace SimTK;
namespace fs = std::filesystem;

namespace {

const double kE = 5e6, kNu = 0.45, kH = 0.006;  // the seed's cartilage (Chapter 3, Eq 4)
const double kPerArea = kE * (1 - kNu) / ((1 + kNu) * (1 - 2 * kNu) * kH);

// Square patch centred (xc, zc), half side L, N x N cells, normals -y.
TriangleMesh flatPatch(double xc, double zc, double L, int N) {
    TriangleMesh m;
    auto id = [&](int i, int j) { return i * (N + 1) + j; };
    for (int i = 0; i <= N; ++i)
        for (int j = 0; j <= N; ++j) m.vertices.emplace_back(xc - L + 2 * L * i / N, 0, zc - L + 2 * L * j / N);
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
            m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

// Sphere (centre C, radius R) below-cap, outward normals.
TriangleMesh cap(const Vec3& C, double R, int rings, int segs) {
    TriangleMesh m;
    m.vertices.push_back(C + Vec3(0, -R, 0));
    for (int r = 1; r <= rings; ++r)
        for (int s = 0; s < segs; ++s) {
            const double th = 1.2 * r / rings, ph = 2 * Pi * s / segs;
            m.vertices.push_back(C + R * Vec3(std::sin(th) * std::cos(ph), -std::cos(th), std::sin(th) * std::sin(ph)));
        }
    auto v = [&](int r, int s) { return r == 0 ? 0 : 1 + (r - 1) * segs + (s % segs); };
    for (int s = 0; s < segs; ++s) m.triangles.push_back({v(0, 0), v(1, s), v(1, s + 1)});
    for (int r = 1; r < rings; ++r)
        for (int s = 0; s < segs; ++s) {
            m.triangles.push_back({v(r, s), v(r + 1, s), v(r + 1, s + 1)});
            m.triangles.push_back({v(r, s), v(r + 1, s + 1), v(r, s + 1)});
        }
    for (int t = 0; t < m.getNumTriangles(); ++t)
        if (dot(m.triangleNormal(t), m.triangleCentroid(t) - C) < 0) std::swap(m.triangles[t][1], m.triangles[t][2]);
    return m;
}

ContactPlane plane(const std::string& name, const Vec3& o, double h, double band = 0, double onset = 0) {
    ContactPlane p;
    p.name = name;
    p.origin_T = o;
    p.halfLength1_m = p.halfLength2_m = h;
    p.edgeBand_m = band;
    p.onsetDepth_m = onset;
    return p;
}

// Tibia free in Ground; femur on a bushing in the tibia (q = the relative pose).
struct Rig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free tibia;
    MobilizedBody::Bushing femur;
    CartilageContact contact;
    State state;
    Rig(const TriangleMesh& mesh, std::vector<ContactPlane> planes) {
        Body::Rigid body(MassProperties(1, Vec3(0), UnitInertia(0.01)));
        tibia = MobilizedBody::Free(matter.Ground(), Transform(), body, Transform());
        femur = MobilizedBody::Bushing(tibia, Transform(), body, Transform());
        contact = CartilageContact(forces, matter, femur.getMobilizedBodyIndex(), mesh, tibia.getMobilizedBodyIndex(),
                                   std::move(planes));
        state = system.realizeTopology();
    }
    void pose(const Transform& X_GT, const Transform& X_TF) {
        tibia.setQToFitTransform(state, X_GT);
        femur.setQToFitTransform(state, X_TF);
        system.realize(state, Stage::Position);
    }
};

const Transform kTibiaPose(Rotation(BodyRotationSequence, 0.3, XAxis, -0.7, YAxis, 0.2, ZAxis), Vec3(0.1, -0.4, 0.05));

// The map's integral over one plane: force sum p A and centre sum p A c / sum p A (plane frame).
void integrate(const ContactPressureMap& m, int p, double& F, Vec3& cop) {
    F = 0;
    Vec3 mom(0);
    for (size_t t = 0; t < m.area_m2.size(); ++t) {
        const double f = m.planePressure_Pa[p][t] * m.area_m2[t];
        F += f;
        mom += f * m.centroid_plane_m[t];
    }
    cop = F > 0 ? mom / F : Vec3(NaN);
}

}  // namespace

TEST(ContactPressureMap, FlatPatchHasEq4UniformPressure) {
    const double L = 0.01, d = 0.0004;
    const int N = 16;
    Rig rig(flatPatch(0.003, -0.002, L, N), {plane("medial", Vec3(0), 0.03)});
    rig.pose(kTibiaPose, Transform(Vec3(0, -d, 0)));
    const ContactPressureMap m = calcContactPressureMap(rig.contact, rig.matter, rig.state, "femur", "tibia");
    ASSERT_EQ(m.pressure_Pa.size(), size_t(2 * N * N));
    for (double p : m.pressure_Pa) EXPECT_NEAR(p, kPerArea * d, 1e-9 * kPerArea * d);  // Eq 4: p = k d
    EXPECT_NEAR(m.planes[0].peakPressure_Pa, kPerArea * d, 1e-9 * kPerArea * d);
    // Pressure x area = the force (4 L^2 k d), centred on the patch centre at depth d.
    double F;
    Vec3 cop;
    integrate(m, 0, F, cop);
    EXPECT_NEAR(F, 4 * L * L * kPerArea * d, 1e-9 * F);
    EXPECT_NEAR((cop - Vec3(0.003, -d, -0.002)).norm(), 0, 1e-12);
    // Frames: the centroids in the plane body are X_PM times those in the mesh body.
    EXPECT_NEAR((m.centroid_plane_m[5] - (m.centroid_mesh_m[5] + Vec3(0, -d, 0))).norm(), 0, 1e-15);
}

TEST(ContactPressureMap, IntegralEqualsTheForceElementsForceAndCentreOfPressure) {
    // Two spherical condyles, tilted and displaced, on two planes with an edge
    // taper (so some triangles carry less than Eq 4's k d) and a quadratic onset.
    TriangleMesh mesh = cap(Vec3(0, 0.02, -0.02), 0.02, 24, 48);
    const TriangleMesh lat = cap(Vec3(0.002, 0.02, 0.02), 0.022, 24, 48);
    const int base = mesh.getNumVertices();
    mesh.vertices.insert(mesh.vertices.end(), lat.vertices.begin(), lat.vertices.end());
    for (auto t : lat.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    Rig rig(mesh, {plane("medial", Vec3(0, 0, -0.02), 0.006, 0.002, 2e-5),
                   plane("lateral", Vec3(0, 0.0003, 0.02), 0.006, 0.002, 2e-5)});
    rig.pose(kTibiaPose,
             Transform(Rotation(BodyRotationSequence, 0.04, XAxis, 0.1, YAxis, -0.05, ZAxis), Vec3(0.001, -0.0016, 0)));
    const ContactPressureMap m = calcContactPressureMap(rig.contact, rig.matter, rig.state);
    for (int p = 0; p < 2; ++p) {
        const double Fel = rig.contact.getNormalForce(rig.state, p);
        ASSERT_GT(Fel, 50) << "plane " << p << " must be loaded for the test to mean anything";
        ASSERT_GT(rig.contact.getNumTrianglesInContact(rig.state, p), 100);
        double F;
        Vec3 cop;
        integrate(m, p, F, cop);
        EXPECT_NEAR(F, Fel, 1e-9 * Fel) << "plane " << p;
        const Vec3 copEl = rig.contact.getCenterOfPressure(rig.state, p);
        EXPECT_NEAR((cop - copEl).norm(), 0, 1e-9 * 0.02) << cop << " vs " << copEl;
        EXPECT_EQ(m.planes[p].force_N, Fel);
    }
    // The edge taper is active: some contact pressures lie below k d of their depth.
    std::vector<TriangleContact> pairs;
    rig.contact.calcTriangleContacts(rig.state, pairs);
    int tapered = 0;
    for (const TriangleContact& c : pairs) tapered += c.pressure_Pa < kPerArea * (c.depth_m - 1e-5) * (1 - 1e-9);
    EXPECT_GT(tapered, 0);
}

TEST(ContactPressureMap, SeparatedSurfacesCarryNoPressure) {
    Rig rig(flatPatch(0, 0, 0.01, 8), {plane("medial", Vec3(0), 0.03)});
    rig.pose(kTibiaPose, Transform(Vec3(0, 1e-4, 0)));  // 0.1 mm above the plane
    const ContactPressureMap m = calcContactPressureMap(rig.contact, rig.matter, rig.state);
    for (double p : m.pressure_Pa) EXPECT_EQ(p, 0.0);
    EXPECT_EQ(m.planes[0].force_N, 0.0);
    EXPECT_EQ(m.planes[0].peakPressure_Pa, 0.0);
    std::vector<TriangleContact> pairs{TriangleContact{}};
    rig.contact.calcTriangleContacts(rig.state, pairs);
    EXPECT_TRUE(pairs.empty());
}

namespace {

// A results folder of the built-in knee: states.sto with the knee pressed
// together by `push_m` along knee_ty at t = 0.5 s (ramp 0 -> push -> 0 over 0..1 s).
fs::path writeResultsFolder(const std::string& name, double push_m) {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string modelFile = (fs::path(KNEESIM_MODEL_DIR) / "knee" / "knee.toml").string();
    KneeModel model(loadModelSpec(modelFile));
    const State s = model.initialState();
    std::vector<std::string> labels;
    for (const auto& c : model.coordinates()) labels.push_back(c.name);
    StoTable t("states", labels);
    for (int r = 0; r <= 10; ++r) {
        std::vector<double> row;
        for (const auto& c : model.coordinates())
            row.push_back(model.coordinateValue(s, c) +
                          (c.name == "knee_ty" ? push_m * (1 - std::abs(r - 5) / 5.0) : 0));
        t.appendRow(0.1 * r, row);
    }
    t.write((dir / "states.sto").string());
    std::ofstream(dir / "summary.json") << nlohmann::json{{"model", modelFile}}.dump();
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST(PressureMaps, ResultsFolderMapsAgreeWithTheContactAtThatState) {
    const fs::path dir = writeResultsFolder("pressure_map_results", 0.0015);
    const std::vector<PressureMapRecord> peaks = writePressureMapsForResults(dir.string(), {});
    // Peaks of total, each plateau and flexion: all at the deepest push, t = 0.5 s.
    ASSERT_GE(peaks.size(), 3u);
    EXPECT_EQ(peaks[0].instant.label, "peak_total");
    EXPECT_NEAR(peaks[0].instant.time_s, 0.5, 1e-12);
    ASSERT_GT(peaks[0].totalForce_N, 20) << "the push must load the knee for the test to mean anything";
    // The same state, evaluated directly.
    KneeModel model(loadModelSpec((fs::path(KNEESIM_MODEL_DIR) / "knee" / "knee.toml").string()));
    State s = model.initialState();
    const KneeModel::Coordinate& ty = model.findCoordinate("knee_ty");
    s.updQ()[model.qIndex(s, ty)] += ty.sign * 0.0015;
    model.system().realize(s, Stage::Position);
    double total = 0;
    for (int p = 0; p < model.contact()->getNumPlanes(); ++p) total += model.contact()->getNormalForce(s, p);
    EXPECT_NEAR(peaks[0].totalForce_N, total, 1e-9 * total);

    // The files: index.json lists the maps; the table's pressure x area sums to the
    // instant's force (to the table's 9 significant digits); the JSON's force is it.
    const fs::path maps = dir / "pressure_maps";
    const nlohmann::json idx = nlohmann::json::parse(slurp(maps / "index.json"));
    ASSERT_EQ(idx["maps"].size(), peaks.size());
    const nlohmann::json inst = nlohmann::json::parse(slurp(maps / "peak_total.json"));
    EXPECT_NEAR(inst["total_force_N"].get<double>(), total, 1e-9 * total);
    std::ifstream csv(maps / "peak_total.csv");
    std::string header, line;
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("triangle,area_m2,centroid_femur_x_m", 0), 0u) << header;
    std::vector<std::string> cols;
    {
        std::stringstream hs(header);
        for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
    }
    const auto col = [&](const std::string& n) { return int(std::find(cols.begin(), cols.end(), n) - cols.begin()); };
    const int ia = col("area_m2"), ip = col("pressure_Pa");
    ASSERT_LT(ip, int(cols.size()));
    double F = 0;
    int rows = 0;
    while (std::getline(csv, line)) {
        std::vector<std::string> v;
        std::stringstream ls(line);
        for (std::string c; std::getline(ls, c, ',');) v.push_back(c);
        ASSERT_EQ(v.size(), cols.size()) << line;
        F += std::stod(v[ia]) * std::stod(v[ip]);
        const double p = std::stod(v[ip]);
        EXPECT_EQ(v.back() == "none", p == 0) << line;  // the plateau column names who carries it
        ++rows;
    }
    EXPECT_EQ(rows, model.contact()->getNumTriangles());
    EXPECT_NEAR(F, total, 1e-6 * total);

    // Requested times: the row nearest each.
    const std::vector<PressureMapRecord> at =
        writePressureMapsForResults(dir.string(), {0.0, 0.52}, (dir / "t").string());
    ASSERT_EQ(at.size(), 2u);
    EXPECT_EQ(at[0].totalForce_N, 0.0) << "at t = 0 the condyles only touch (zero depth)";
    EXPECT_NEAR(at[1].instant.time_s, 0.5, 1e-12);
    EXPECT_TRUE(fs::exists(dir / "t" / (at[1].instant.label + ".csv")));
}

TEST(PressureMaps, BadInputIsAnInputErrorNamingIt) {
    const fs::path dir = writeResultsFolder("pressure_map_bad", 0.001);
    auto message = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no InputError");
    };
    EXPECT_NE(message([&] { writePressureMapsForResults(dir.string(), {1.5}); }).find("outside the run"),
              std::string::npos);
    EXPECT_NE(message([&] { writePressureMapsForResults(dir.string(), {NaN}); }).find("outside the run"),
              std::string::npos);
    const fs::path empty = fs::path(KNEESIM_TEST_TMP_DIR) / "pressure_map_empty";
    fs::create_directories(empty);
    EXPECT_NE(message([&] { writePressureMapsForResults(empty.string(), {}); }).find("states.sto: missing"),
              std::string::npos);
    std::ofstream(dir / "summary.json") << R"({"model": "/nonexistent/knee.toml"})";
    EXPECT_NE(message([&] { writePressureMapsForResults(dir.string(), {}); }).find("unknown model"), std::string::npos);
    std::ofstream(dir / "summary.json") << R"({"condition": "elastic"})";
    EXPECT_NE(message([&] { writePressureMapsForResults(dir.string(), {}); }).find("summary.json: model"),
              std::string::npos);
}
