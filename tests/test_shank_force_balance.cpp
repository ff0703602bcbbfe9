// Tests of the loading diagnostic's force bookkeeping (tests/diagnostics/
// ShankForceBalance.h), the basis of the anterior-shift figures in
// docs/investigations/loading_anterior_shift.md: on the first windows of the study's
// inertial condition,
//  - Newton closes: the sources' forces on the shank and foot add up to their
//    momentum rate (nothing is left unclassified or counted twice);
//  - the load is the study file's linear law F(theta) along the tibia's
//    anterior axis, and its moment about the knee is F times the station's
//    distance below it (models/studies/chapter4_loads.toml);
//  - gravity on the supine shank and foot lies in the tibia's sagittal plane
//    and equals their weight (seed Chapter 4: pelvis tilted 90 deg, hip 20 deg);
//  - the patellar tendon pulls the tibia anteriorly when its sagittal angle is
//    positive (PatellarTendonGeometry.h's sign).
#include "diagnostics/ShankForceBalance.h"
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/LoadingStudy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace kneesim;

namespace {

struct InertialRun {
    LoadingStudy study = loadLoadingStudy(defaultLoadingStudyFile());
    const NamedLinearLoad* load = nullptr;
    KneeFlexionResult result;
    std::vector<ShankForceRow> rows;
    double shankMass_kg = 0;
};

const InertialRun& inertialRun() {
    static const InertialRun run = [] {
        InertialRun r;
        const LoadingCondition& c = r.study.condition(r.study.contrast);  // the inertial condition
        KneeFlexionStudy fs = r.study.flexion;
        fs.duration_s = 0.1;
        EXPECT_EQ(c.linearForces.size(), 1u);
        r.load = r.study.loads.findLinearForce(c.linearForces.at(0));
        fs.linearLoads.push_back(*r.load);
        std::vector<SimTK::State> states;
        r.result = runKneeFlexionStudy(
            fs, {}, {1, [&](const SimTK::State& s, const MuscleCmcWindow&, double) { states.push_back(s); }});
        ShankForceNames names{r.study.analysis.flexionCoordinate, r.study.analysis.anteriorCoordinate,
                              r.study.analysis.internalRotationCoordinate, r.study.analysis.superiorPatellaCoordinate,
                              r.study.analysis.quadriceps};
        r.rows = shankForceBalance(*r.result.model, states, names);
        const KneeModel& m = *r.result.model;
        const SimTK::MobilizedBodyIndex tibia = m.body(m.tibiaBodyName()).getMobilizedBodyIndex();
        for (SimTK::MobilizedBodyIndex b(1); b < m.matter().getNumBodies(); ++b) {
            SimTK::MobilizedBodyIndex a = b;
            while (a != SimTK::GroundIndex && a != tibia)
                a = m.matter().getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex();
            if (a == tibia) r.shankMass_kg += m.matter().getMobilizedBody(b).getBodyMass(states.front());
        }
        return r;
    }();
    return run;
}

const char* kSources[] = {"load", "gravity", "pt", "muscles", "lig_other", "contact", "damping"};

}  // namespace

TEST(ShankForceBalance, NewtonClosesOverTheSources) {
    const InertialRun& r = inertialRun();
    ASSERT_FALSE(r.result.outcome.failed) << r.result.outcome.failure.cause;
    ASSERT_GE(r.rows.size(), 9u);
    for (const ShankForceRow& row : r.rows)
        for (int k : {0, 1}) {
            double sum = 0, scale = 0;
            for (const char* s : kSources) {
                sum += row.f.at(s)[k];
                scale = std::max(scale, std::abs(row.f.at(s)[k]));
            }
            // The tendon, contact and ligaments carry hundreds of newtons: a force
            // left out or counted twice would show far above rounding.
            EXPECT_NEAR(sum, row.f.at("ma")[k], 1e-6 * scale) << "t = " << row.t << ", component " << k;
        }
}

TEST(ShankForceBalance, LoadIsTheStudyLawAlongTheTibiasAnteriorAxis) {
    const InertialRun& r = inertialRun();
    ASSERT_TRUE(r.load);
    const AngleLinearLoadParams& p = r.load->params;
    ASSERT_NEAR(p.direction_B[1], 0.0, 1e-12);  // the checks below assume a force along x_T
    for (const ShankForceRow& row : r.rows) {
        // The load's angle is the knee flexion (chapter4_loads.toml: "exactly the model's knee flexion").
        const double F = p.magnitude(row.flex_deg * SimTK::Pi / 180) * p.direction_B[0] / p.direction_B.norm();
        EXPECT_NEAR(row.f.at("load")[0], F, 1e-9 * std::max(1.0, std::abs(F))) << "t = " << row.t;
        EXPECT_NEAR(row.f.at("load")[1], 0.0, 1e-9);
        // flexion moment about the tibia origin of F x_T at (0, y, 0): -(r x F)_z = y F
        EXPECT_NEAR(row.f.at("load")[2], p.station_B_m[1] * F, 1e-9 * std::max(1.0, std::abs(F)));
    }
    // Near full extension (the task starts at 5 deg) the inertial law pushes anteriorly.
    EXPECT_GT(r.rows.front().f.at("load")[0], 0.0);
}

TEST(ShankForceBalance, GravityIsTheSupineShanksWeightInItsSagittalPlane) {
    const InertialRun& r = inertialRun();
    const double weight_N = r.shankMass_kg * 9.80665;
    ASSERT_GT(weight_N, 30.0);  // tibia + foot of Appendix B: 4.7 kg
    for (const ShankForceRow& row : r.rows) {
        const SimTK::Vec3& g = row.f.at("gravity");
        // the knee's adduction and the foot's axes tilt it out of the plane by a few degrees at most
        EXPECT_NEAR(std::hypot(g[0], g[1]), weight_N, 0.01 * weight_N) << "t = " << row.t;
        // supine, thigh raised 20 deg, knee at 5 deg: the shank points 15 deg up,
        // so gravity is mostly along its posterior axis
        EXPECT_LT(g[0], -0.9 * weight_N);
    }
}

TEST(ShankForceBalance, TendonPullsTheTibiaAnteriorlyAtAPositiveSagittalAngle) {
    const InertialRun& r = inertialRun();
    for (const ShankForceRow& row : r.rows) {
        ASSERT_GT(row.pt_N, 0.0);
        ASSERT_GT(row.ptAngle_deg, 0.0);
        EXPECT_GT(row.f.at("pt")[0], 0.0);
        // its anterior share is at most sin of the sagittal angle plus the bundles' spread
        EXPECT_LT(row.f.at("pt")[0] / row.pt_N, std::sin((row.ptAngle_deg + 5) * SimTK::Pi / 180));
    }
}
