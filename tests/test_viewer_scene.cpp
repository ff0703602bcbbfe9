// The 3-D viewer's scene (viewer/, KneeSim::viewer), without a display: what KneeScene draws per frame is checked against the model's own
// readouts (the contact force arrow at the centre of pressure, 1 mm per 20 N;
// a BodyLoad's arrow), the colour scales against the cartilage colour the
// headless snapshot test looks for (the replay's states: test_states_replay.cpp).
#include "kneesim/BodyLoad.h"
#include "kneesim/CartilageContact.h"
#include "kneesim/ExternalLoadSeries.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/KneeScene.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/StoTable.h"
#include "kneesim/ViewerWindow.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

std::string kneeFile() {
    return (fs::path(KNEESIM_MODEL_DIR) / "knee" / "knee.toml").string();
}

// Sorts decorations by kind (Simbody does not export DecorativeArrow::isInstanceOf).
class Kinds : public SimTK::DecorativeGeometryImplementation {
public:
    std::vector<SimTK::DecorativeArrow> arrows;
    int lines = 0;
    void implementPointGeometry(const SimTK::DecorativePoint&) override {}
    void implementLineGeometry(const SimTK::DecorativeLine&) override { ++lines; }
    void implementBrickGeometry(const SimTK::DecorativeBrick&) override {}
    void implementCylinderGeometry(const SimTK::DecorativeCylinder&) override {}
    void implementCircleGeometry(const SimTK::DecorativeCircle&) override {}
    void implementSphereGeometry(const SimTK::DecorativeSphere&) override {}
    void implementEllipsoidGeometry(const SimTK::DecorativeEllipsoid&) override {}
    void implementFrameGeometry(const SimTK::DecorativeFrame&) override {}
    void implementTextGeometry(const SimTK::DecorativeText&) override {}
    void implementMeshGeometry(const SimTK::DecorativeMesh&) override {}
    void implementMeshFileGeometry(const SimTK::DecorativeMeshFile&) override {}
    void implementTorusGeometry(const SimTK::DecorativeTorus&) override {}
    void implementArrowGeometry(const SimTK::DecorativeArrow& a) override { arrows.push_back(a); }
    void implementConeGeometry(const SimTK::DecorativeCone&) override {}
};

Kinds sortKinds(const SimTK::Array_<SimTK::DecorativeGeometry>& g) {
    Kinds k;
    for (const auto& d : g) d.implementGeometry(k);
    return k;
}

std::vector<SimTK::DecorativeArrow> arrows(const SimTK::Array_<SimTK::DecorativeGeometry>& g) {
    return sortKinds(g).arrows;
}

}  // namespace

TEST(ViewerScene, ContactArrowStartsAtTheCentreOfPressureWithOneMillimetrePer20Newton) {
    KneeModel model(loadModelSpec(kneeFile()));
    const KneeScene scene(model);
    SimTK::State s = model.initialState();
    // Press the tibia 1 mm up into the femur: both plateaus carry load.
    s.updQ()[model.qIndex(s, model.findCoordinate("knee_ty"))] += 1e-3;
    model.system().realize(s, SimTK::Stage::Velocity);
    const CartilageContact& c = *model.contact();
    SimTK::Array_<SimTK::DecorativeGeometry> out;
    scene.appendFrameDecorations(s, out);
    const std::vector<SimTK::DecorativeArrow> a = arrows(out);
    int loaded = 0;
    for (int p = 0; p < c.getNumPlanes(); ++p) loaded += c.getNormalForce(s, p) > 0;
    ASSERT_GE(loaded, 1) << "the pressed knee has no contact";
    ASSERT_EQ(int(a.size()), loaded);  // one arrow per loaded plateau, no body loads yet
    int k = 0;
    for (int p = 0; p < c.getNumPlanes(); ++p) {
        if (!(c.getNormalForce(s, p) > 0)) continue;
        const SimTK::Vec3 cop = c.getCenterOfPressureInGround(s, p), f = c.getForceOnMeshBody(s, p)[1];
        EXPECT_NEAR((a[k].getStartPoint() - cop).norm(), 0, 1e-12);
        const SimTK::Vec3 d = a[k].getEndPoint() - a[k].getStartPoint();
        EXPECT_NEAR(d.norm(), c.getNormalForce(s, p) * 1e-3 / 20, 1e-9);  // 1 mm per 20 N
        EXPECT_GT(SimTK::dot(d, f), 0.999 * d.norm() * f.norm());         // along the force on the femur
        ++k;
    }
    // Every ligament bundle is drawn: at least one line each.
    EXPECT_GE(sortKinds(out).lines, model.ligaments()->getNumBundles());
}

TEST(ViewerScene, BodyLoadArrowAtItsStationAlongItsForceInGround) {
    KneeModel model(loadModelSpec(kneeFile()));
    const BodyLoad& load = model.addBodyLoad(model.tibiaBodyName(), model.femurBodyName());
    const KneeScene scene(model);
    SimTK::State s = model.initialState();
    const SimTK::Vec3 station(0.01, -0.05, 0.02), force_F(100, 0, 0);
    load.setLoad(s, force_F, station, SimTK::Vec3(0));
    SimTK::Array_<SimTK::DecorativeGeometry> out;
    scene.appendFrameDecorations(s, out);
    const SimTK::Vec3 at = model.body(model.tibiaBodyName()).findStationLocationInGround(s, station);
    const SimTK::Vec3 f_G = model.body(model.femurBodyName()).getBodyRotation(s) * force_F;
    bool found = false;
    for (const SimTK::DecorativeArrow& a : arrows(out))
        if ((a.getStartPoint() - at).norm() < 1e-12) {
            found = true;
            EXPECT_NEAR((a.getEndPoint() - (at + f_G * 5e-5)).norm(), 0, 1e-12);  // 100 N: 5 mm
        }
    EXPECT_TRUE(found) << "no arrow at the load's point";
}

// A measured load (cmc's ExternalLoadSeries, e.g. a force plate's GRF) is drawn
// from the file's point along the file's force: constant rows, force and point
// in ground; then the point in the loaded body's frame.
TEST(ViewerScene, ExternalLoadSeriesArrowAtTheFilesPointAlongItsForce) {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "viewer_grf";
    fs::create_directories(dir);
    const std::string file = (dir / "grf.mot").string();
    {
        std::ofstream f(file);
        f << "grf\nversion=1\nnRows=5\nnColumns=7\ninDegrees=no\nendheader\n"
             "time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\t"
             "ground_force_pz\n";
        for (int i = 0; i < 5; ++i) f << 0.1 * i << "\t40\t700\t-20\t0.1\t-0.05\t0.03\n";
    }
    for (const LoadFrame pointFrame : {LoadFrame::Ground, LoadFrame::Body}) {
        KneeModel model(loadModelSpec(kneeFile()));
        ExternalLoadColumns cols;
        cols.forceIdentifier = "ground_force_v";
        cols.pointIdentifier = "ground_force_p";
        cols.pointExpressedIn = pointFrame;
        addExternalLoadSeries(model, model.tibiaBodyName(), file, cols);
        ASSERT_EQ(model.getNumDrawnLoads(), 1);
        const KneeScene scene(model);
        SimTK::State s = model.initialState();
        s.setTime(0.2);
        model.system().realize(s, SimTK::Stage::Position);
        SimTK::Array_<SimTK::DecorativeGeometry> out;
        scene.appendFrameDecorations(s, out);
        const SimTK::Vec3 p(0.1, -0.05, 0.03), f_G(40, 700, -20);
        const SimTK::Vec3 at =
            pointFrame == LoadFrame::Ground ? p : model.body(model.tibiaBodyName()).findStationLocationInGround(s, p);
        bool found = false;
        for (const SimTK::DecorativeArrow& a : arrows(out))
            if ((a.getStartPoint() - at).norm() < 1e-9) {
                found = true;
                EXPECT_NEAR((a.getEndPoint() - (at + f_G * 5e-5)).norm(), 0, 1e-9);  // 700 N: 35 mm
            }
        EXPECT_TRUE(found) << "no arrow at the load's point";
    }
}

TEST(ViewerScene, ColourScalesStayFarFromTheCartilageColour) {
    const SimTK::Vec3 cartilage = KneeSceneStyle{}.cartilage;
    EXPECT_EQ(strainColour(std::nan(""), 0.1), strainColour(-0.01, 0.1));  // slack: grey
    EXPECT_NEAR((strainColour(0.1, 0.1) - SimTK::Vec3(0.9, 0, 0)).norm(), 0, 1e-12);
    EXPECT_NEAR((activationColour(1) - SimTK::Vec3(0.9, 0.05, 0.05)).norm(), 0, 1e-12);
    for (double x = 0; x <= 1.0001; x += 0.05) {
        EXPECT_GT((strainColour(0.2 * x, 0.1) - cartilage).norm(), 0.6) << x;
        EXPECT_GT((activationColour(x) - cartilage).norm(), 0.6) << x;
    }
    const KneeSceneStyle st;
    for (const SimTK::Vec3& c : {st.bone, st.plateau, st.wrapSurface, st.contactArrow, st.loadArrow})
        EXPECT_GT((c - cartilage).norm(), 0.6);
}

TEST(ViewerWindow, NoDisplayIsBadInputNamingTheOption) {
    const char* had = std::getenv("DISPLAY");
    const std::string saved = had ? had : "";
    unsetenv("DISPLAY");
    try {
        checkCanVisualize("--visualize");
        ADD_FAILURE() << "no error without a display";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--visualize"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no X display"), std::string::npos) << e.what();
    }
    if (had) setenv("DISPLAY", saved.c_str(), 1);
}
