// kneesim-passive-envelope: the quasi-static passive flexion path of a 6-dof
// knee model (each angle the zero-load equilibrium of the secondary coordinates
// and the patella, laxity-rig conditions), written as the spline table a
// kinematic knee reads (KinematicKnee.h):
//   kneesim-passive-envelope --out models/lower_limb/kinematic_knee.csv --max-flexion 90 --step 5
// Exit codes: RELIABILITY.md. An angle without equilibrium fails the run (exit
// 1): the table goes to OUT.failed, with a comment line before each such row,
// and OUT keeps the previous table.
#include "kneesim/InputError.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/ModelFile.h"
#include "kneesim/StoTable.h"
#include "kneesim/TibiofemoralJoint.h"
#include "program/ModelChangeOptions.h"
#include "program/NumericOption.h"
#include "program/ProgramRun.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <sstream>

using namespace kneesim;

int main(int argc, char** argv) {
    CLI::App app{"kneesim-passive-envelope: quasi-static passive flexion path as a kinematic-knee table"};
    std::string studyFile = defaultLaxityStudyFile(), modelFile, out = "kinematic_knee.csv";
    double maxFlexion = 90, step = 5;
    std::optional<double> tolerance;
    app.add_option("--study", studyFile, "laxity study file: the rig's conditions and solver options")
        ->capture_default_str();
    app.add_option("--model", modelFile, "6-dof knee model file; default: the study file's");
    program::ModelChangeOptions modelChanges;
    modelChanges.declare(app);
    app.add_option("--out", out, "CSV to write")->capture_default_str();
    app.add_option("--max-flexion", maxFlexion, "deg")->capture_default_str()->check(program::FiniteRange(5.0, 120.0));
    app.add_option("--step", step, "deg")->capture_default_str()->check(program::FiniteRange(0.5, 30.0));
    app.add_option("--tolerance", tolerance, "equilibrium tolerance (N or N m); default: the study file's")
        ->check(program::FinitePositive(1e3));
    return program::runMain(
        "kneesim-passive-envelope", app, argc, argv, out, program::OutputKind::File, [&](program::ProgramRun& run) {
            LaxityStudy study = loadLaxityStudy(studyFile);
            if (tolerance) study.options.equilibrium.forceTolerance = *tolerance;
            if (modelFile.empty()) modelFile = study.modelFile;
            const ModelChanges changes = modelChanges.changes();
            LaxityRig rig(prepareLaxitySpec(loadChangedModel(modelFile, nullptr, changes, "model changes"),
                                            study.conditions, studyFile));
            const KneeModel& m = rig.model();
            SimTK::State s = m.initialState();
            const LaxityOptions& o = study.options;
            std::string removed;
            for (const auto& b : study.conditions.removedBundles) removed += (removed.empty() ? "" : ", ") + b;
            std::ostringstream csv;
            csv << "# Quasi-static passive flexion envelope of " << modelFile << "\n";
            for (const std::string& n : changes.notes()) csv << "# model changed: " << n << "\n";
            csv << "# (kneesim-passive-envelope: zero-load equilibrium of the secondary coordinates and\n"
                << "# the patella at each flexion; gravity off, " << (removed.empty() ? "no bundle" : removed)
                << " removed, vastii passive).\n"
                << "knee_flexion_rad,knee_adduction_rad,knee_internal_rotation_rad,knee_tx_m,knee_ty_m,knee_tz_m,"
                   "patella_ty_m\n";
            int failed = 0;
            for (double a = 0; a <= maxFlexion + 1e-9 && !run.stopRequested(); a += step) {
                EquilibriumResult r = rig.solveNeutral(s, a, o);
                if (!r.converged) {
                    ++failed;
                    std::fprintf(stderr, "warning: %g deg: %s\n", a, r.message.c_str());
                    csv << "# no equilibrium at " << a
                        << " deg (the row below is where the solver stopped): " << r.message << "\n";
                }
                TibiofemoralCoordinates c = TibiofemoralJoint::getCoordinates(s, m.tibiofemoral());
                char row[256];
                std::snprintf(row, sizeof row, "%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f\n", c.flexion_rad, c.adduction_rad,
                              c.internalRotation_rad, c.translation_m[0], c.translation_m[1], c.translation_m[2],
                              m.patellaTy(s));
                csv << row;
            }
            writeTextFileAtomically(run.out().string(), csv.str());
            std::printf("wrote the table (%d angles without equilibrium)\n", failed);
            run.stopIfRequested();
            if (failed > 0) run.fail(std::to_string(failed) + " flexion angles without equilibrium");
        });
}
