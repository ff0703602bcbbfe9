// StatesReplay (knee_plugin): the one way a recorded run becomes States of its
// model again (viewer, pressure maps, gait analysis). Checked against the
// values written into the table: coordinates (value = sign * q) in radians and
// in degrees, speeds, nearest and last-before rows, the
// coverage rules and the transform the gait analysis filters with.
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "kneesim/StatesReplay.h"
#include "kneesim/StoTable.h"
#include "kneesim/ThelenMuscle.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace kneesim;

namespace {

std::string kneeFile() {
    return std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";
}

fs::path tmpDir() {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "states_replay";
    fs::create_directories(dir);
    return dir;
}

}  // namespace

TEST(StatesReplay, SetsCoordinatesFromRadianAndDegreeTables) {
    KneeModel model(loadModelSpec(kneeFile()));
    const fs::path dir = tmpDir();
    StoTable rad("states", {"knee_flexion", "knee_tx", "knee_flexion_u", "unrelated"});
    rad.appendRow(0.0, {0.1, 0.001, 0.5, 7});
    rad.appendRow(0.5, {0.6, 0.002, -0.25, 7});
    rad.write((dir / "rad.sto").string());
    StoTable deg("kinematics", {"knee_flexion"}, /*inDegrees=*/true);
    deg.appendRow(0.0, {30});
    deg.write((dir / "deg.sto").string());
    const auto& flex = model.findCoordinate("knee_flexion");
    const auto& tx = model.findCoordinate("knee_tx");
    SimTK::State s = model.initialState();
    const StatesReplay a(model, (dir / "rad.sto").string(), StatesReplay::Coverage::AnyCoordinate);
    EXPECT_EQ(a.numRows(), 2);
    EXPECT_EQ(a.numCoordinatesMatched(), 2);
    EXPECT_EQ(a.rowAtOrBefore(0.49), 0);
    EXPECT_EQ(a.rowAtOrBefore(0.5), 1);
    EXPECT_EQ(a.rowAtOrBefore(-1), 0);
    EXPECT_EQ(a.rowAt(0.3, "--times"), 1);  // nearest
    EXPECT_THROW(a.rowAt(0.6, "--times"), InputError);
    a.apply(1, s);
    EXPECT_DOUBLE_EQ(s.getTime(), 0.5);
    EXPECT_NEAR(model.coordinateValue(s, flex), 0.6, 1e-15);
    EXPECT_NEAR(model.coordinateValue(s, tx), 0.002, 1e-15);
    EXPECT_NEAR(model.coordinateSpeed(s, flex), -0.25, 1e-15);
    const StatesReplay b(model, (dir / "deg.sto").string(), StatesReplay::Coverage::AnyCoordinate);
    b.apply(0, s);
    EXPECT_NEAR(model.coordinateValue(s, flex), 30 * SimTK::Pi / 180, 1e-12);

    StoTable other("states", {"hip_flexion"});
    other.appendRow(0.0, {0.1});
    other.write((dir / "other.sto").string());
    try {
        StatesReplay c(model, (dir / "other.sto").string(), StatesReplay::Coverage::AnyCoordinate);
        ADD_FAILURE() << "a table without the model's coordinates was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no column names a coordinate of the model"), std::string::npos)
            << e.what();
    }
}

TEST(StatesReplay, AnAnalysisReplayNeedsEveryCoordinateAndNamesTheFirstMissing) {
    KneeModel model(loadModelSpec(kneeFile()));
    StoTable t("states", {"knee_flexion"});
    t.appendRow(0.0, {0.1});
    try {
        StatesReplay r(model, t, "partial.sto");
        ADD_FAILURE() << "a table lacking coordinates was accepted for an analysis";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("partial.sto"), std::string::npos) << what;
        EXPECT_NE(what.find("missing: the model's coordinate"), std::string::npos) << what;
    }
    EXPECT_THROW(StatesReplay(model, StoTable("states", {"knee_flexion"}), "empty.sto"), InputError);
}

TEST(StatesReplay, PosesEveryRowAndTransformsTheSeries) {
    KneeModel model(loadModelSpec(kneeFile()));
    std::vector<std::string> labels;
    for (const auto& c : model.coordinates()) labels.push_back(c.name);
    StoTable t("states", labels);
    SimTK::State ref = model.initialState();
    for (int r = 0; r < 3; ++r) {
        std::vector<double> row;
        for (const auto& c : model.coordinates()) row.push_back(model.coordinateValue(ref, c));
        row[0] += 0.1 * r;  // the first coordinate moves, the rest stay at the reference
        t.appendRow(0.01 * r, row);
    }
    StatesReplay replay(model, t, "memory.sto");
    EXPECT_EQ(replay.numCoordinatesMatched(), int(model.coordinates().size()));
    const auto& first = model.coordinates().front();
    const double v0 = model.coordinateValue(replay.pose(0), first);
    EXPECT_NEAR(model.coordinateValue(replay.pose(2), first), v0 + 0.2, 1e-12);
    // A transform of each series (the gait analysis low-passes them) is what poses.
    replay.transformCoordinates([](const std::vector<double>& v) {
        std::vector<double> out(v.size(), v.front());
        return out;
    });
    EXPECT_NEAR(model.coordinateValue(replay.pose(2), first), v0, 1e-12);
    EXPECT_DOUBLE_EQ(replay.pose(2).getTime(), 0.02);
}
