// gait_inverse_dynamics: the net joint moments the gait study's inputs ask of
// the model (why CMC co-contracts in loading response).
//
// Along the trial's filtered, mapped kinematics (GaitStudy.h loadGaitTrial:
// the tracked and prescribed coordinates' splines, value, speed and
// acceleration) with the right foot's measured GRF applied as the study
// applies it (ExternalLoadSeries: force and centre of pressure in ground, free
// torque, on the model's foot body), gravity, and nothing else (muscles,
// ligaments, contact off), Simbody's calcResidualForceIgnoringConstraints
// gives each mobility's generalized force: the net joint moment the muscles
// and reserves must supply. The knee's secondary coordinates (and patella)
// are at the model's defaults, at rest. Sign as the coordinates: + = a flexor
// (hip, knee) or dorsiflexor (ankle) moment; normal walking needs an extensor
// (knee, hip) moment in loading response (Winter 2009), i.e. negative here.
//
// Also the centre of pressure relative to the model's calcaneus, talus and
// tibia origins (lab x forward, z right; m) and the GRF (N).
//
// A diagnostic, not a study: prints one row per percent of the gait cycle
// (CSV). Usage: gait_inverse_dynamics [STUDY_FILE] [KNEE] [BODY_MASS_KG]
#include "kneesim/ExternalLoadSeries.h"
#include "kneesim/GaitStudy.h"
#include "kneesim/ModelFile.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

using namespace kneesim;

namespace {

SimTK::Vector_<SimTK::SpatialVec> appliedBodyForces(const KneeModel& model, const SimTK::State& s,
                                                    const ExternalLoadSeries& grf, const SimTK::MobilizedBody& foot,
                                                    const SimTK::Vec3& g, bool withGrf = true) {
    const SimTK::SimbodyMatterSubsystem& matter = model.matter();
    SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
        const double m = mb.getBodyMass(s);
        const SimTK::Vec3 com = mb.getBodyMassCenterStation(s);
        mb.applyForceToBodyPoint(s, com, m * g, F);
    }
    if (!withGrf) return F;
    const ExternalLoadSample l = grf.sampleAt(s.getTime());
    const SimTK::Vec3 station = foot.findStationAtGroundPoint(s, l.point_m);
    foot.applyForceToBodyPoint(s, station, l.force_N, F);
    foot.applyBodyTorque(s, l.torque_Nm, F);
    return F;
}

}  // namespace

int run(int argc, char** argv) {
    const std::string studyFile = argc > 1 ? argv[1] : defaultGaitStudyFile();
    const std::string kneeName = argc > 2 ? argv[2] : "intact";
    const double mass_kg = argc > 3 ? std::stod(argv[3]) : 73.5;  // the trial's subject (models/gait/README.md)
    const GaitStudy st = loadGaitStudy(studyFile);
    KneeModel model(loadModelSpec(st.knee(kneeName).modelFile));
    const GaitTrial tr = loadGaitTrial(st, model);
    if (tr.modelForces.size() != 1) {
        std::fprintf(stderr, "expected one ExternalForce on the model, got %zu\n", tr.modelForces.size());
        return 1;
    }
    const ExternalForceEntry& e = tr.modelForces.front();
    ExternalLoadColumns cols;
    cols.forceIdentifier = e.forceIdentifier;
    cols.pointIdentifier = e.pointIdentifier;
    cols.torqueIdentifier = e.torqueIdentifier;
    TimeSeriesOptions lo;
    lo.requiredSpan = TimeSpan{tr.cycle.start_s, tr.cycle.end_s};
    const ExternalLoadSeries grf = addExternalLoadSeries(model, e.appliedToBody, tr.grfFile, cols, lo);
    const SimTK::MobilizedBody& foot = model.body(e.appliedToBody);
    const SimTK::Vec3 g = model.spec().gravity_m_per_s2;
    SimTK::State s = model.system().getDefaultState();
    const SimTK::SimbodyMatterSubsystem& matter = model.matter();
    const char* hip = "hip_flexion";
    const char* knee = "knee_flexion";
    const char* ankle = "ankle_angle";
    std::printf(
        "percent,time_s,hip_deg,knee_deg,ankle_deg,hip_Nm_per_kg,knee_Nm_per_kg,ankle_Nm_per_kg,"
        "grf_x_N,grf_y_N,cop_minus_calcn_x_m,cop_minus_calcn_z_m,cop_minus_talus_x_m,cop_minus_tibia_x_m,"
        "calcn_y_m,knee_motion_Nm_per_kg,knee_gravity_Nm_per_kg,knee_grf_Nm_per_kg,knee_qddot_rad_per_s2,"
        "max_qdot_mismatch\n");
    for (int pct = 0; pct <= 100; ++pct) {
        const double t = tr.cycle.timeAt(pct);
        s.setTime(t);
        s.updU() = 0;
        SimTK::Vector udot(s.getNU(), 0.0);
        for (const auto& [name, f] : tr.trajectories) {
            const KneeModel::Coordinate& c = model.findCoordinate(name);
            const SimTK::Vector tv(1, t);
            s.updQ()[model.qIndex(s, c)] = c.sign * f->calcValue(tv);
            s.updU()[model.uIndex(s, c)] = c.sign * f->calcDerivative(std::vector<int>{0}, tv);
            udot[model.uIndex(s, c)] = c.sign * f->calcDerivative(std::vector<int>{0, 0}, tv);
        }
        model.system().realize(s, SimTK::Stage::Velocity);
        double mismatch = 0;  // u = qdot assumed for the trajectories' coordinates: checked
        for (const auto& [name, f] : tr.trajectories) {
            const KneeModel::Coordinate& c = model.findCoordinate(name);
            mismatch = std::max(mismatch, std::abs(s.getQDot()[model.qIndex(s, c)] - s.getU()[model.uIndex(s, c)]));
        }
        const SimTK::Vector_<SimTK::SpatialVec> F = appliedBodyForces(model, s, grf, foot, g);
        SimTK::Vector tau;
        matter.calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0), F, udot, tau);
        // Parts (linear in the applied forces): motion alone (no gravity, no
        // GRF), and the GRF's part (full minus the run without it).
        SimTK::Vector tauMotion, tauNoGrf;
        const SimTK::Vector_<SimTK::SpatialVec> none(matter.getNumBodies(),
                                                     SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
        matter.calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0), none, udot, tauMotion);
        matter.calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0),
                                                    appliedBodyForces(model, s, grf, foot, g, false), udot, tauNoGrf);
        auto part = [&](const SimTK::Vector& v, const char* n) {
            const KneeModel::Coordinate& c = model.findCoordinate(n);
            return c.sign * v[model.uIndex(s, c)] / mass_kg;
        };
        auto moment = [&](const char* n) { return part(tau, n); };
        auto deg = [&](const char* n) { return model.coordinateValue(s, model.findCoordinate(n)) * 180 / SimTK::Pi; };
        const ExternalLoadSample l = grf.sampleAt(t);
        const SimTK::Vec3 calcn = foot.getBodyOriginLocation(s);
        const SimTK::Vec3 talus = model.body("talus").getBodyOriginLocation(s);
        const SimTK::Vec3 tibia = model.body("tibia").getBodyOriginLocation(s);
        std::printf(
            "%d,%.4f,%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.1f,%.1f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.1f,%.2g\n", pct,
            t, deg(hip), deg(knee), deg(ankle), moment(hip), moment(knee), moment(ankle), l.force_N[0], l.force_N[1],
            l.point_m[0] - calcn[0], l.point_m[2] - calcn[2], l.point_m[0] - talus[0], l.point_m[0] - tibia[0],
            calcn[1], part(tauMotion, knee), part(tauNoGrf, knee) - part(tauMotion, knee),
            moment(knee) - part(tauNoGrf, knee),
            udot[model.uIndex(s, model.findCoordinate(knee))] * model.findCoordinate(knee).sign, mismatch);
    }
    return 0;
}

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // InputError names the file and field
        std::fprintf(stderr, "gait_inverse_dynamics: %s\n", e.what());
        return 2;
    }
}
