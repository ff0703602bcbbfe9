// loading_shear_diagnostic: where the anterior-posterior shear on the shank
// comes from in each condition of a loading study (why the
// inertial-minus-elastic anterior tibia translation is what it is).
//
// Runs each condition of the study as kneesim-loading does (runKneeFlexionStudy
// with the condition's loads), keeps every window's State, and for each one
// sums the forces on the shank and foot (the tibia and every body outboard of
// it) by source, in the tibia frame (x anterior, y superior; moments about the
// tibia origin, + = -z, i.e. knee flexion): the study's load, gravity, the
// patellar tendon bundles, the other ligament bundles, tibiofemoral contact,
// the muscles (those crossing only the ankle cancel), and the residual (the
// shank's and foot's momentum rate). The passive knee (ligaments other than
// the tendon, and contact) carries what the rest leaves: their difference
// between conditions over the difference of the translation is the knee's
// effective AP stiffness in the loaded state.
//
// Also per window: knee_tx/ty (the tibia origin in the femur frame, the seed's
// definition, Chapter 3), the same displacement from its full-extension
// position along the tibia's anterior axis, quadriceps tendon forces, the
// patellar tendon tension and sagittal angle (PatellarTendonGeometry.h).
//
// A diagnostic, not a study: writes <condition>.csv and <condition>_modes.csv
// per condition (loading_shear_summary.py prints the band means; figures in
// docs/investigations/loading_anterior_shift.md). Usage: loading_shear_diagnostic OUT_DIR [STUDY_FILE] [DURATION_S]
#include "ShankForceBalance.h"
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/LoadingStudy.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace kneesim;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR [STUDY_FILE] [DURATION_S]\n", argv[0]);
        return 2;
    }
    const std::string out = argv[1];
    const LoadingStudy study = loadLoadingStudy(argc > 2 ? argv[2] : defaultLoadingStudyFile());
    const double duration = argc > 3 ? std::stod(argv[3]) : study.flexion.duration_s;
    std::filesystem::create_directories(out);
    for (const LoadingCondition& c : study.conditions) {
        KneeFlexionStudy fs = study.flexion;
        fs.studyFile = study.studyFile;
        fs.duration_s = duration;
        for (const std::string& n : c.linearForces) fs.linearLoads.push_back(*study.loads.findLinearForce(n));
        for (const std::string& n : c.torsionSprings) fs.torsionSprings.push_back(*study.loads.findTorsionSpring(n));
        std::vector<SimTK::State> states;
        KneeFlexionResult r = runKneeFlexionStudy(
            fs, {}, {1, [&](const SimTK::State& s, const MuscleCmcWindow&, double) { states.push_back(s); }});
        if (r.outcome.failed) std::fprintf(stderr, "%s failed: %s\n", c.name.c_str(), r.outcome.failure.cause.c_str());
        ShankForceNames names;
        names.flexion = study.analysis.flexionCoordinate;
        names.anterior = study.analysis.anteriorCoordinate;
        names.internalRotation = study.analysis.internalRotationCoordinate;
        names.superiorPatella = study.analysis.superiorPatellaCoordinate;
        names.quadriceps = study.analysis.quadriceps;
        const std::vector<ShankForceRow> rows = shankForceBalance(*r.model, states, names);
        writeShankForceCsv(rows, out + "/" + c.name + ".csv");
        writeKneeModes(*r.model, states, names, out + "/" + c.name + "_modes.csv");
        std::printf("%s: %zu windows written to %s/%s.csv\n", c.name.c_str(), rows.size(), out.c_str(), c.name.c_str());
    }
    return 0;
}
