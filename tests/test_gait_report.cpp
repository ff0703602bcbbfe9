// GaitAnalysis and GaitReport on a synthetic results folder written here with
// StoTable (knee-only model models/knee/knee.toml): flexion follows a known
// cosine, the other coordinates are constant, so the tibia turns about the
// femur's z axis through its own origin and every phase's helical axis,
// sagittal intersection and angle are known in closed form; muscle forces,
// contact and excitations are chosen so each comparison row has a known value
// and verdict. One knee of the report is not run.
#include "kneesim/CartilageContact.h"
#include "kneesim/GaitReport.h"
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/MomentArmAboutAxis.h"
#include "kneesim/StoTable.h"
#include "program/SpawnedProgram.h"

#include <array>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {

const double kDeg = M_PI / 180;
const double kBW = 735;  // the seed's subject: 0.2 BW = 147 N
// Cycle 0.2-1.2 s; the record runs 0-1.4 s at 100 Hz (filter edges outside the cycle).
const double kHS = 0.2, kTO = 0.8, kNHS = 1.2;

std::string kneeModel() {
    return std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";
}

double percentAt(double t) {
    return 100 * (t - kHS) / (kNHS - kHS);
}
// Flexion: 0 at heel strike, 40 deg at 50 % of the cycle (a 1 Hz cosine: the 6 Hz filter passes it).
double flexion_rad(double t) {
    return 20 * kDeg * (1 - std::cos(2 * M_PI * (t - kHS)));
}

struct KneeSpec {
    double tx_m, internal_rad;
    double vastusPeak_N, rectusPeak_N;
    double lateralCopShift_m;  // added to the lateral plateau's AP centre
};

// tyPush: (time, m) rows where knee_ty is raised by that much (pressing the knee together).
void writeKnee(const fs::path& dir, const KneeSpec& k, int lastRow = 140,
               const std::vector<std::pair<double, double>>& tyPush = {}) {
    fs::create_directories(dir);
    KneeModel model(loadModelSpec(kneeModel()));
    std::vector<std::string> labels;
    for (const auto& c : model.coordinates()) labels.push_back(c.name);
    for (const auto& c : model.coordinates()) labels.push_back(c.name + "_u");
    const SimTK::State s0 = model.initialState();
    StoTable states("states", labels), forces("muscle_forces", {"vastus_lateralis", "rectus_femoris"}),
        contact("contact", {"lateral_force", "lateral_cop_x", "lateral_cop_y", "lateral_cop_z", "lateral_area",
                            "medial_force", "medial_cop_x", "medial_cop_y", "medial_cop_z", "medial_area"}),
        ex("excitations", {"tibialis_anterior", "soleus"}),
        tracking(
            "tracking",
            {"knee_flexion_target", "knee_flexion_value", "knee_flexion_error", "knee_flexion_desired_acceleration"},
            true),
        reserves("reserves", {"reserve_knee_flexion"}), ligaments("ligament_forces", {"patlig"});
    for (int i = 0; i <= lastRow; ++i) {
        const double t = 0.01 * i, p = percentAt(t);
        std::vector<double> row;
        for (const auto& c : model.coordinates()) {
            double v = model.coordinateValue(s0, c);
            if (c.name == "knee_flexion") v = flexion_rad(t);
            if (c.name == "knee_internal_rotation") v = k.internal_rad;
            if (c.name == "knee_adduction") v = 2 * kDeg;
            if (c.name == "knee_tx") v = k.tx_m;
            for (const auto& [at, push] : tyPush)
                if (c.name == "knee_ty" && std::abs(t - at) < 1e-9) v += push;
            row.push_back(v);
        }
        for (size_t j = 0; j < model.coordinates().size(); ++j) row.push_back(0);
        states.appendRow(t, row);
        // Vastus lateralis: a bump peaking at 10 % of the cycle; rectus femoris a constant.
        const double bump = std::exp(-std::pow((p - 10) / 5, 2));
        forces.appendRow(t, {k.vastusPeak_N * bump, k.rectusPeak_N});
        // Stance (0-60 %): lateral 1.5 BW, medial up to 2.5 BW at 10 %; swing: unloaded.
        const bool stance = p >= -1e-9 && p <= 60 + 1e-9;  // 0-60 % inclusive despite rounding
        const double lat = stance ? 1.5 * kBW : 0.0, med = stance ? 2.5 * kBW * bump : 0.0;
        // Lateral centre: AP from +16 to -16 mm over stance (excursion 32 mm), ML 22 mm.
        const double ap = 0.016 * std::cos(M_PI * std::clamp(p, 0.0, 60.0) / 60) + k.lateralCopShift_m;
        contact.appendRow(t, {lat, ap, -0.02, 0.022, 1e-4, med, 0.001, -0.02, -0.021, 1e-4});
        // Tibialis anterior on exactly where Winter's table says (0-15 and 55-100 %); soleus never.
        const bool ta = (p >= 0 && p < 15) || (p >= 55 && p <= 100);
        ex.appendRow(t, {ta ? 0.8 : 0.05, 0.01});
        tracking.appendRow(t, {0, 0, (i % 2 ? 1.0 : -1.0) * 1.5, 0});  // |error| 1.5 deg throughout
        reserves.appendRow(t, {i % 2 ? 3.0 : -4.0});
        ligaments.appendRow(t, {100});
    }
    states.write((dir / "states.sto").string());
    forces.write((dir / "muscle_forces.sto").string());
    contact.write((dir / "contact.sto").string());
    ex.write((dir / "excitations.sto").string());
    tracking.write((dir / "tracking.sto").string());
    reserves.write((dir / "reserves.sto").string());
    ligaments.write((dir / "ligament_forces.sto").string());
}

void writeText(const fs::path& p, const std::string& s) {
    std::ofstream(p) << s;
}

// A report file on knee.toml for all three knees (only two are written).
std::string reportFile(const fs::path& dir) {
    writeText(dir / "emg.toml", R"(source = "test"
[[muscles]]
emg = "tibialis anterior"
model_muscles = ["tibialis_anterior"]
on_percent = [[0, 15], [55, 100]]
peak_percent = 5
)");
    const std::string model = kneeModel();
    std::ostringstream s;
    s << "[knees]\nkinematic = \"" << model << "\"\nintact = \"" << model << "\"\nacl_deficient = \"" << model << "\"\n"
      << R"([analysis]
low_pass_Hz = 6.0
filter_order = 2
rotation_sequence = "zxy"
sagittal_plane_normal = [0.0, 0.0, 1.0]
muscles = ["vastus_lateralis", "rectus_femoris"]
contact_threshold_N = 10.0
tendon_geometry_model = ")"
      << model << R"("
emg_timing = "emg.toml"
emg_threshold_fraction = 0.25
emg_threshold_above_minimum = true
emg_min_on_percent = 5.0
emg_merge_gap_percent = 5.0
[[analysis.phases]]
name = "load acceptance"
start_percent = 0.0
end_percent = 16.0
[[analysis.phases]]
name = "midstance"
start_percent = 16.0
end_percent = 40.0
[[analysis.phases]]
name = "terminal stance"
start_percent = 40.0
end_percent = 55.0
[[analysis.phases]]
name = "pre-swing"
start_percent = 55.0
end_percent = 60.0
[[analysis.phases]]
name = "initial swing"
start_percent = 60.0
end_percent = 75.0
[[analysis.phases]]
name = "mid-swing"
start_percent = 75.0
end_percent = 90.0
[[analysis.phases]]
name = "terminal swing"
start_percent = 90.0
end_percent = 100.0
[[analysis.kinematics]]
name = "flexion"
component = "rotation_1"
sign = -1
unit = "deg"
[[analysis.kinematics]]
name = "internal_rotation"
component = "rotation_3"
sign = 1
unit = "deg"
[[analysis.kinematics]]
name = "anterior_translation"
component = "translation_x"
sign = 1
unit = "mm"
[[analysis.plateaus]]
name = "lateral"
ap_axis = "x"
ml_axis = "z"
ap_sign = 1
ml_sign = 1
[[analysis.plateaus]]
name = "medial"
ap_axis = "x"
ml_axis = "z"
ap_sign = 1
ml_sign = 1
[tracking]
coordinate = "knee_flexion"
max_mean_abs_error = 2.0
[verdict]
within_fraction = 0.5
[[comparison]]
key = "ir"
quantity = "peak internal rotation, intact - kinematic"
unit = "deg"
source = "test"
knee = "intact"
against = "kinematic"
series = "internal_rotation"
statistic = "max"
window_percent = [0.0, 25.0]
seed = 4.0
[[comparison]]
key = "vl"
quantity = "peak VL, intact - kinematic"
unit = "N"
source = "test"
knee = "intact"
against = "kinematic"
series = "force.vastus_lateralis"
statistic = "max"
window = "cycle"
seed = 74.0
[[comparison]]
key = "rf"
quantity = "peak RF, intact - kinematic"
unit = "N"
source = "test"
knee = "intact"
against = "kinematic"
series = "force.rectus_femoris"
statistic = "max"
window = "cycle"
seed = 163.0
[[comparison]]
key = "acl"
quantity = "anterior, ACL-deficient - intact"
unit = "mm"
source = "test"
knee = "acl_deficient"
against = "intact"
series = "anterior_translation"
statistic = "max"
window = "stance"
seed = 11.0
[[comparison]]
key = "excursion"
quantity = "lateral AP excursion, intact"
unit = "mm"
source = "test"
knee = "intact"
series = "stance_path.lateral.ap_excursion"
statistic = "max"
window = "stance"
seed = 32.0
[[comparison]]
key = "lateral_shift"
quantity = "lateral mean AP, intact - kinematic"
unit = "mm"
source = "test"
knee = "intact"
against = "kinematic"
series = "stance_path.lateral.ap_mean"
statistic = "mean"
window = "stance"
seed = -4.5
[[comparison]]
key = "medial_bw"
quantity = "peak medial contact, load acceptance, intact"
unit = "BW"
source = "test"
knee = "intact"
series = "contact_bw.medial"
statistic = "max"
window = "load acceptance"
seed = 2.5
[[comparison]]
key = "fha"
quantity = "FHA height, load acceptance, intact - kinematic"
unit = "mm"
source = "test"
knee = "intact"
against = "kinematic"
series = "phase.intersection_y"
statistic = "mean"
window = "load acceptance"
seed_direction = -1
[[comparison]]
key = "flexion_peak_phase"
quantity = "phase of peak flexion, intact"
unit = ""
source = "test"
knee = "intact"
series = "flexion"
statistic = "phase_of_max"
window = "cycle"
seed_phases = ["terminal stance"]
)";
    writeText(dir / "report.toml", s.str());
    return (dir / "report.toml").string();
}

fs::path freshDir(const std::string& name) {
    const fs::path d = fs::path(KNEESIM_TEST_TMP_DIR) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void writeCycle(const fs::path& dir) {
    writeText(dir / "gait_cycle.json",
              "{\"foot\": \"calcn_r\", \"heel_strike_s\": 0.2, \"toe_off_s\": 0.8, "
              "\"next_heel_strike_s\": 1.2, \"threshold_N\": 20, \"body_weight_N\": 735}");
}

const KneeSpec kKinematic{0.000, 0 * kDeg, 500, 400, 0.0};
const KneeSpec kIntact{0.005, 5 * kDeg, 574, 350, -0.004};

}  // namespace

TEST(GaitAnalysis, HelicalAxisPerPhaseIsTheFlexionAxisThroughTheTibiaOrigin) {
    const fs::path dir = freshDir("gait_analysis_fha");
    writeKnee(dir / "intact", kIntact);
    writeCycle(dir);
    const GaitReportConfig cfg = readGaitReportFile(reportFile(dir));
    const GaitCycleInfo cycle = readGaitCycleJson((dir / "gait_cycle.json").string());
    const GaitKneeAnalysis a = analyseGaitKnee("intact", kneeModel(), (dir / "intact").string(), cycle, cfg.analysis);
    ASSERT_EQ(a.phases.size(), 7u);
    ASSERT_EQ(a.time_s.size(), 101u);
    EXPECT_NEAR(a.percent.front(), 0, 1e-9);
    EXPECT_NEAR(a.percent.back(), 100, 1e-9);

    // The tibia origin in the femur at heel strike: the axis passes through it.
    KneeModel model(loadModelSpec(kneeModel()));
    SimTK::State s = model.initialState();
    for (const auto& c : model.coordinates()) {
        if (c.name == "knee_internal_rotation") s.updQ()[model.qIndex(s, c)] = c.sign * kIntact.internal_rad;
        if (c.name == "knee_adduction") s.updQ()[model.qIndex(s, c)] = c.sign * 2 * kDeg;
        if (c.name == "knee_tx") s.updQ()[model.qIndex(s, c)] = c.sign * kIntact.tx_m;
        if (c.name == "knee_flexion") s.updQ()[model.qIndex(s, c)] = 0;
    }
    model.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X_GF = model.body(model.femurBodyName()).getBodyTransform(s);
    const SimTK::Vec3 p = (~X_GF * model.body(model.tibiaBodyName()).getBodyTransform(s)).p();

    for (const GaitPhaseAxis& g : a.phases) {
        const double fa = flexion_rad(kHS + g.window.start_percent / 100),
                     fb = flexion_rad(kHS + g.window.end_percent / 100);
        SCOPED_TRACE(g.window.name);
        ASSERT_TRUE(g.axis.defined);
        // Flexion = -extension about +z: flexing turns the tibia about -z.
        EXPECT_NEAR(g.axis.direction[2], fb > fa ? -1 : 1, 1e-9);
        // The filter passes the 1 Hz cosine to within 0.1 %; the rotation is its change over the phase.
        EXPECT_NEAR(g.axis.angle_rad, std::abs(fb - fa), 2e-3 * 40 * kDeg);
        EXPECT_NEAR(g.axis.translation_m, 0, 1e-9);
        ASSERT_TRUE(g.hasIntersection);
        EXPECT_NEAR(g.intersection_m[0], p[0], 1e-9);
        EXPECT_NEAR(g.intersection_m[1], p[1], 1e-9);
        EXPECT_TRUE(g.ptMomentArm_m > 0.02 && g.ptMomentArm_m < 0.07) << g.ptMomentArm_m;
    }

    // The secondary kinematics are the constants written; flexion the cosine.
    const auto& ir = *a.find("internal_rotation");
    const auto& ant = *a.find("anterior_translation");
    const auto& flex = *a.find("flexion");
    for (size_t i = 0; i < ir.size(); ++i) {
        EXPECT_NEAR(ir[i], 5, 1e-9);
        EXPECT_NEAR(flex[i], flexion_rad(a.time_s[i]) / kDeg, 0.05);
    }
    EXPECT_NEAR(ant[0], 1000 * p[0], 1e-9);

    // Contact in BW and the stance path (0-60 % written, toe-off at 60 %).
    EXPECT_NEAR((*a.find("contact_bw.lateral"))[10], 1.5, 1e-12);
    EXPECT_NEAR((*a.find("contact_bw.total"))[10], 1.5 + 2.5, 1e-12);  // 10 % is the medial peak
    const CentreOfPressurePath& lat = a.stancePaths.at("lateral");
    EXPECT_NEAR(lat.apExcursion_m, 0.032, 1e-9);
    EXPECT_NEAR(lat.mlMean_m, 0.022, 1e-12);
    EXPECT_TRUE(std::isnan((*a.find("cop_ap.lateral")).back()));  // swing: unloaded

    // Tracking and reserves: |error| 1.5 deg; reserves alternate 3 and -4 N m.
    ASSERT_EQ(a.tracking.size(), 1u);
    EXPECT_NEAR(a.tracking[0].meanAbsError, 1.5, 1e-12);
    EXPECT_NEAR(a.tracking[0].peakReserve, 4, 1e-12);
    EXPECT_NEAR(a.tracking[0].rmsReserve, std::sqrt((50 * 9.0 + 51 * 16.0) / 101), 1e-9);

    // Tibialis anterior on where the reference is.
    ASSERT_EQ(a.emg.size(), 1u);
    EXPECT_GT(a.emg[0].agreement.overlap_fraction, 0.97);
}

TEST(GaitAnalysis, MomentArmMatchesTheTendonLineAboutTheAxis) {
    // Eq 8 checked on one pose with the ligament set's own attachment points (the
    // analysis reads them from the model file): the axis is z through the tibia origin.
    const fs::path dir = freshDir("gait_analysis_ma");
    writeKnee(dir / "intact", kIntact);
    writeCycle(dir);
    const GaitReportConfig cfg = readGaitReportFile(reportFile(dir));
    const GaitCycleInfo cycle = readGaitCycleJson((dir / "gait_cycle.json").string());
    const GaitKneeAnalysis a = analyseGaitKnee("intact", kneeModel(), (dir / "intact").string(), cycle, cfg.analysis);
    const GaitPhaseAxis& la = a.phases[0];  // 0-16 %, middle 8 %
    KneeModel model(loadModelSpec(kneeModel()));
    SimTK::State s = model.initialState();
    for (const auto& c : model.coordinates()) {
        double v = model.coordinateValue(s, c);
        if (c.name == "knee_internal_rotation") v = kIntact.internal_rad;
        if (c.name == "knee_adduction") v = 2 * kDeg;
        if (c.name == "knee_tx") v = kIntact.tx_m;
        if (c.name == "knee_flexion") v = (*a.find("flexion"))[8] * kDeg;  // the filtered flexion at 8 %
        s.updQ()[model.qIndex(s, c)] = c.sign * v;
    }
    model.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X_GF = model.body(model.femurBodyName()).getBodyTransform(s);
    const LigamentSet& lig = *model.ligaments();
    std::vector<BundleForce> unit;
    const auto tibia = model.body(model.tibiaBodyName()).getMobilizedBodyIndex();
    for (const std::string& b : model.patellarTendonBundles()) {
        const int i = lig.findBundle(b);
        const bool insT = lig.getBundle(i).insertionBody == tibia;
        const SimTK::Vec3 pT = insT ? lig.getInsertionInGround(s, i) : lig.getOriginInGround(s, i);
        const SimTK::Vec3 pO = insT ? lig.getOriginInGround(s, i) : lig.getInsertionInGround(s, i);
        unit.push_back({~X_GF * pT, ~X_GF.R() * (pO - pT).normalize()});
    }
    const LineOfAction line = lineOfActionFromBundles(unit);
    const double expected = momentArm(la.axis.point_m, la.axis.direction, line.point_m, line.direction);
    // The analysis interpolates the line between the samples at 8 % (exactly a sample here).
    EXPECT_NEAR(la.ptMomentArm_m, expected, 1e-6);
}

TEST(GaitReport, ComparisonOfTwoKneesWithOneNotRun) {
    const fs::path dir = freshDir("gait_report_e2e");
    writeKnee(dir / "kinematic", kKinematic);
    writeKnee(dir / "intact", kIntact);
    writeCycle(dir);
    const GaitReportResult r = writeGaitReport({dir.string(), {}, reportFile(dir)});
    ASSERT_EQ(r.knees.size(), 2u);
    ASSERT_EQ(r.missingKnees, std::vector<std::string>{"acl_deficient"});
    std::map<std::string, GaitComparisonRow> rows;
    for (const GaitComparisonRow& row : r.rows) rows[row.spec.key] = row;
    EXPECT_NEAR(rows["ir"].kneesim, 5, 1e-6);  // 5 - 0 deg against 4: within 50 %
    EXPECT_EQ(rows["ir"].verdict, "within 50 %");
    EXPECT_NEAR(rows["vl"].kneesim, 74, 1e-6);
    EXPECT_EQ(rows["vl"].verdict, "within 50 %");
    EXPECT_NEAR(rows["rf"].kneesim, -50, 1e-9);
    EXPECT_EQ(rows["rf"].verdict, "off");
    EXPECT_EQ(rows["acl"].verdict, "not run");
    EXPECT_NEAR(rows["excursion"].kneesim, 32, 1e-6);
    EXPECT_NEAR(rows["lateral_shift"].kneesim, -4, 1e-6);
    EXPECT_EQ(rows["lateral_shift"].verdict, "within 50 %");
    EXPECT_NEAR(rows["medial_bw"].kneesim, 2.5, 1e-9);
    // Only tx differs: the axis passes through the tibia origins, same height: no inferior shift.
    EXPECT_NEAR(rows["fha"].kneesim, 0, 1e-6);
    EXPECT_EQ(rows["flexion_peak_phase"].kneesimText, "terminal stance");  // 50 % is in 40-55 %
    EXPECT_EQ(rows["flexion_peak_phase"].verdict, "same phase");

    for (const char* f : {"summary.md", "summary.json", "intact/gait_series.sto", "intact/gait_phases.sto",
                          "kinematic/gait_series.sto"})
        EXPECT_TRUE(fs::exists(dir / f)) << f;
    std::ifstream in(dir / "summary.json");
    const nlohmann::json js = nlohmann::json::parse(in);
    EXPECT_EQ(js["missing_knees"][0], "acl_deficient");
    EXPECT_EQ(js["tracking"]["intact"][0]["within_limit"], true);
    EXPECT_DOUBLE_EQ(js["cycle"]["threshold_N"].get<double>(), 20);
    // The series file reads back (labels hold no spaces: the EMG name "tibialis anterior" is sanitised).
    const StoTable series = readStoFile((dir / "intact/gait_series.sto").string(), NonFiniteValues::Keep);
    EXPECT_EQ(series.numRows(), 101);
    EXPECT_NEAR(series.column("excitation.tibialis_anterior")[5], 0.8, 1e-12);
    EXPECT_NEAR(series.column("contact_bw.lateral")[10], 1.5, 1e-12);
    const StoTable phases = readStoFile((dir / "intact/gait_phases.sto").string(), NonFiniteValues::Keep);
    EXPECT_EQ(phases.numRows(), 7);
}

// Pressure maps: with [[pressure_map]] windows each knee with
// a contact gets the map at the row of peak total contact force within each
// window. knee_ty presses the knee together by 2 mm at one row in load
// acceptance (t = 0.28 s, 8 % of the cycle) and one in terminal stance (0.68 s,
// 48 %), so the maps fall exactly there and carry that row's force.
TEST(GaitReport, PressureMapsAtThePeakContactForceOfEachWindow) {
    const fs::path dir = freshDir("gait_report_pressure_maps");
    writeKnee(dir / "intact", kIntact, 140, {{0.28, 0.002}, {0.68, 0.002}});
    writeCycle(dir);
    const std::string report = reportFile(dir);
    std::ofstream(report, std::ios::app)
        << "[[pressure_map]]\nlabel = \"load_acceptance\"\nwindow = \"load acceptance\"\n"
           "[[pressure_map]]\nlabel = \"late_stance\"\nwindow = \"terminal stance\"\n";
    const GaitReportResult r = writeGaitReport({dir.string(), {}, report});
    ASSERT_EQ(r.knees.size(), 1u);
    std::ifstream in(dir / "summary.json");
    const nlohmann::json js = nlohmann::json::parse(in);
    ASSERT_TRUE(js["pressure_maps"].contains("intact")) << js["pressure_map_warnings"];
    const nlohmann::json& maps = js["pressure_maps"]["intact"];
    ASSERT_EQ(maps.size(), 2u);
    EXPECT_EQ(maps[0]["label"], "load_acceptance");
    EXPECT_NEAR(maps[0]["time_s"].get<double>(), 0.28, 1e-9);
    EXPECT_EQ(maps[1]["label"], "late_stance");
    EXPECT_NEAR(maps[1]["time_s"].get<double>(), 0.68, 1e-9);
    // The map's force is the contact of the model at that row's pose.
    KneeModel model(loadModelSpec(kneeModel()));
    SimTK::State s = model.initialState();
    for (const auto& c : model.coordinates()) {
        double v = model.coordinateValue(s, c);
        if (c.name == "knee_flexion") v = flexion_rad(0.28);
        if (c.name == "knee_internal_rotation") v = kIntact.internal_rad;
        if (c.name == "knee_adduction") v = 2 * kDeg;
        if (c.name == "knee_tx") v = kIntact.tx_m;
        if (c.name == "knee_ty") v += 0.002;
        s.updQ()[model.qIndex(s, c)] = c.sign * v;
    }
    model.system().realize(s, SimTK::Stage::Position);
    double total = 0;
    for (int p = 0; p < model.contact()->getNumPlanes(); ++p) total += model.contact()->getNormalForce(s, p);
    ASSERT_GT(total, 100);
    EXPECT_NEAR(maps[0]["total_force_N"].get<double>(), total, 1e-6 * total);
    EXPECT_TRUE(fs::exists(dir / "intact" / "pressure_maps" / "load_acceptance.csv"));
    EXPECT_TRUE(fs::exists(dir / "intact" / "pressure_maps" / "late_stance.json"));
    std::ifstream md(dir / "summary.md");
    const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("intact/pressure_maps/load_acceptance.csv"), std::string::npos);
    EXPECT_NE(text.find("intact/pressure_maps/late_stance.png"), std::string::npos);
}

TEST(GaitAnalysis, ARecordEndingInsideTheCycleIsAnalysedWhereItCovers) {
    // A run that failed at 0.75 s (55 % of the cycle): what it computed is
    // analysed, the later phases have no axis, and the summary says why.
    const fs::path dir = freshDir("gait_analysis_partial");
    writeKnee(dir / "intact", kIntact, 75);
    writeCycle(dir);
    const GaitReportConfig cfg = readGaitReportFile(reportFile(dir));
    const GaitCycleInfo cycle = readGaitCycleJson((dir / "gait_cycle.json").string());
    const GaitKneeAnalysis a = analyseGaitKnee("intact", kneeModel(), (dir / "intact").string(), cycle, cfg.analysis);
    EXPECT_EQ(a.time_s.size(), 56u);         // 0..55 %
    EXPECT_TRUE(a.phases[2].axis.defined);   // terminal stance ends at 55 %: covered
    EXPECT_FALSE(a.phases[3].axis.defined);  // pre-swing is not
    EXPECT_TRUE(std::isnan(a.phases[6].ptMomentArm_m));
    bool warned = false;
    for (const std::string& w : a.warnings) warned |= w.find("does not cover the cycle") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(GaitReport, VerdictAtItsEdges) {
    GaitComparisonSpec row;
    const GaitVerdictRule rule{0.5};
    row.seed = 4;
    EXPECT_EQ(gaitVerdict(row, 6, rule), "within 50 %");  // |6 - 4| = 0.5 * 4
    EXPECT_EQ(gaitVerdict(row, 2, rule), "within 50 %");
    EXPECT_EQ(gaitVerdict(row, 6.0001, rule), "same direction");
    EXPECT_EQ(gaitVerdict(row, 1.9999, rule), "same direction");
    EXPECT_EQ(gaitVerdict(row, 0, rule), "off");
    EXPECT_EQ(gaitVerdict(row, -0.1, rule), "off");
    EXPECT_EQ(gaitVerdict(row, NAN, rule), "n/a");
    row.seed = -6;
    EXPECT_EQ(gaitVerdict(row, -3, rule), "within 50 %");
    EXPECT_EQ(gaitVerdict(row, -2.99, rule), "same direction");
    EXPECT_EQ(gaitVerdict(row, 1, rule), "off");
    row.seed = NAN;
    row.seedDirection = -1;
    EXPECT_EQ(gaitVerdict(row, -0.1, rule), "same direction");
    EXPECT_EQ(gaitVerdict(row, 0, rule), "off");
    EXPECT_EQ(gaitVerdict(row, 2, rule), "off");
}

TEST(GaitReport, BadInputNamesTheFileAndField) {
    const fs::path dir = freshDir("gait_report_bad");
    writeText(dir / "gait_cycle.json",
              "{\"foot\": \"calcn_r\", \"heel_strike_s\": 0.2, \"toe_off_s\": 1.5, "
              "\"next_heel_strike_s\": 1.2, \"threshold_N\": 20, \"body_weight_N\": 735}");
    try {
        readGaitCycleJson((dir / "gait_cycle.json").string());
        FAIL() << "events out of order accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("gait_cycle.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("toe_off_s"), std::string::npos) << e.what();
    }
    std::string report = reportFile(dir);
    std::ifstream in(report);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    writeText(dir / "typo.toml", text + "\n[extra]\nx = 1\n");
    EXPECT_THROW(readGaitReportFile((dir / "typo.toml").string()), InputError);
    std::string badSeries = text;
    badSeries.replace(badSeries.find("statistic = \"max\""), 17, "statistic = \"median\"");
    writeText(dir / "stat.toml", badSeries);
    try {
        readGaitReportFile((dir / "stat.toml").string());
        FAIL() << "unknown statistic accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("statistic"), std::string::npos) << e.what();
    }
    // A per-phase or stance-path field the report does not compute (it would be
    // "n/a" on every run) is refused when the file is read, naming the field;
    // the fields it does compute are accepted.
    auto withRow = [&](const std::string& series) {
        return text + "\n[[comparison]]\nkey = \"field\"\nquantity = \"q\"\nunit = \"mm\"\nsource = \"test\"\n" +
               "knee = \"intact\"\nseries = \"" + series + "\"\nstatistic = \"max\"\nwindow = \"stance\"\nseed = 1.0\n";
    };
    for (const std::string good : {"phase.pt_moment_arm", "phase.intersection_y", "stance_path.medial.ml_mean"}) {
        writeText(dir / "field.toml", withRow(good));
        EXPECT_NO_THROW(readGaitReportFile((dir / "field.toml").string())) << good;
    }
    {
        std::string t = withRow("phase.pt_moment_arm");
        t.replace(t.rfind("seed = 1.0"), 10, "seed = 0.0");
        writeText(dir / "zero.toml", t);
        try {
            readGaitReportFile((dir / "zero.toml").string());
            FAIL() << "seed = 0 accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
        }
    }
    for (const auto& [series, what] :
         std::vector<std::array<std::string, 2>>{{"phase.pt_moment_arms", "pt_moment_arms"},
                                                 {"stance_path.lateral.ap_range", "ap_range"},
                                                 {"stance_path.central.ap_excursion", "central"}}) {
        writeText(dir / "field.toml", withRow(series));
        try {
            readGaitReportFile((dir / "field.toml").string());
            FAIL() << series << " accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("field.toml"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("series"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    }
    // A comparison naming a series the analysis does not make.
    {
        const fs::path d2 = freshDir("gait_report_bad_series");
        writeCycle(d2);
        writeKnee(d2 / "intact", kIntact);
        writeKnee(d2 / "kinematic", kKinematic);
        reportFile(d2);  // its emg.toml
        std::string t = text;
        t.replace(t.find("series = \"force.rectus_femoris\""), 31, "series = \"force.gastrocnemius\"");
        writeText(d2 / "series.toml", t);
        try {
            writeGaitReport({d2.string(), {}, (d2 / "series.toml").string()});
            FAIL() << "unknown series accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("series.toml"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("force.gastrocnemius"), std::string::npos) << e.what();
        }
    }
    // A knee folder missing a column the report names.
    writeCycle(dir);
    writeKnee(dir / "intact", kIntact);
    StoTable f("muscle_forces", {"vastus_lateralis"});
    const StoTable states = readStoFile((dir / "intact/states.sto").string());
    for (int i = 0; i < states.numRows(); ++i) f.appendRow(states.time(i), {0});
    f.write((dir / "intact/muscle_forces.sto").string());
    try {
        writeGaitReport({dir.string(), {}, report});
        FAIL() << "missing column accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("muscle_forces.sto"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("rectus_femoris"), std::string::npos) << e.what();
    }
}

TEST(KneesimGaitReport, RewritesTheComparisonAndRefusesBadInput) {
    const fs::path dir = freshDir("kneesim_gait_report");
    writeKnee(dir / "intact", kIntact);
    writeCycle(dir);
    const std::string report = reportFile(dir);
    const auto ok = test::runProgram("kneesim-gait-report", {dir.string(), "--report", report, "--no-plots"},
                                     (dir / "log.txt").string(), 300);
    EXPECT_EQ(ok.exitCode, 0) << ok.output;
    EXPECT_TRUE(fs::exists(dir / "summary.md"));
    {
        // Each series' unit as the report file declares it (the plot script labels axes from these).
        std::ifstream in(dir / "summary.json");
        const nlohmann::json js = nlohmann::json::parse(in);
        ASSERT_TRUE(js.contains("series_units")) << js.dump();
        EXPECT_EQ(js["series_units"].value("anterior_translation", ""), "mm");
        EXPECT_EQ(js["series_units"].value("internal_rotation", ""), "deg");
        EXPECT_EQ(js["series_units"].value("force.vastus_lateralis", ""), "N");
    }
    // With plots (tools/plot_gait.py through Debian's python3 and matplotlib, which tools/setup.sh installs):
    // every figure of one knee is drawn.
    const auto plotted = test::runProgram("kneesim-gait-report", {dir.string(), "--report", report},
                                          (dir / "log_plots.txt").string(), 300);
    EXPECT_EQ(plotted.exitCode, 0) << plotted.output;
    for (const char* png : {"excitations_vs_emg.png", "secondary_kinematics.png", "fha_direction.png",
                            "fha_intersection_pt_moment_arm.png", "ligament_forces.png", "muscle_forces.png",
                            "contact_paths.png", "contact_forces_bw.png"})
        EXPECT_TRUE(fs::exists(dir / png)) << png << "\n" << plotted.output;
    const auto bad = test::runProgram("kneesim-gait-report", {(dir / "nowhere").string(), "--report", report},
                                      (dir / "log2.txt").string(), 60);
    EXPECT_EQ(bad.exitCode, 2) << bad.output;
    fs::remove(dir / "gait_cycle.json");
    const auto noCycle = test::runProgram("kneesim-gait-report", {dir.string(), "--report", report, "--no-plots"},
                                          (dir / "log3.txt").string(), 60);
    EXPECT_EQ(noCycle.exitCode, 2) << noCycle.output;
    EXPECT_NE(noCycle.output.find("gait_cycle.json"), std::string::npos) << noCycle.output;
}

// A knee whose record ends inside a row's window (its CMC failed) gets that
// row's number over what it covers but no verdict; a knee whose record cannot
// be read at all is left out (with why) and the others are still compared.
TEST(GaitReport, APartialOrUnreadableKneeIsNotJudged) {
    const fs::path dir = freshDir("gait_report_partial");
    writeKnee(dir / "kinematic", kKinematic);
    writeKnee(dir / "intact", kIntact, 40);  // fails at 0.4 s, 20 % of the cycle
    fs::create_directories(dir / "acl_deficient");
    {
        std::ofstream broken(dir / "acl_deficient" / "states.sto");
        broken << "not a storage file\n";
    }
    writeCycle(dir);
    const GaitReportResult r = writeGaitReport({dir.string(), {}, reportFile(dir)});
    ASSERT_EQ(r.knees.size(), 2u);
    ASSERT_EQ(r.missingKnees, std::vector<std::string>{"acl_deficient"});
    ASSERT_EQ(r.notAnalysed.size(), 1u);
    EXPECT_NE(r.notAnalysed[0].find("states.sto"), std::string::npos) << r.notAnalysed[0];
    std::map<std::string, GaitComparisonRow> rows;
    for (const GaitComparisonRow& row : r.rows) rows[row.spec.key] = row;
    // Whole-cycle and stance rows of the intact knee: not covered by 0-20 %.
    EXPECT_EQ(rows["vl"].verdict.rfind("record ends at 20 %", 0), 0u) << rows["vl"].verdict;
    EXPECT_EQ(rows["excursion"].verdict.rfind("record ends at", 0), 0u) << rows["excursion"].verdict;
    EXPECT_EQ(rows["flexion_peak_phase"].verdict.rfind("record ends at", 0), 0u);
    EXPECT_EQ(rows["acl"].verdict, "not run");
}

// The shipped report file's phases are the seed's seven (Chapter 5, "Gait
// Simulation": events at 16, 40, 55, 60, 75 and 90 % of the cycle), contiguous
// from heel strike to heel strike.
TEST(GaitReport, TheDefaultPhasesAreTheSeedsSeven) {
    const GaitReportConfig cfg = readGaitReportFile(defaultGaitReportFile());
    const std::vector<std::pair<std::string, double>> seed = {
        {"load acceptance", 16}, {"midstance", 40}, {"terminal stance", 55}, {"pre-swing", 60},
        {"initial swing", 75},   {"mid-swing", 90}, {"terminal swing", 100}};
    ASSERT_EQ(cfg.analysis.phases.size(), seed.size());
    double start = 0;
    for (size_t i = 0; i < seed.size(); ++i) {
        EXPECT_EQ(cfg.analysis.phases[i].name, seed[i].first);
        EXPECT_DOUBLE_EQ(cfg.analysis.phases[i].start_percent, start);
        EXPECT_DOUBLE_EQ(cfg.analysis.phases[i].end_percent, seed[i].second);
        start = seed[i].second;
    }
}
