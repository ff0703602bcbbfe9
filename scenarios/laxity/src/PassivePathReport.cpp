#include "kneesim/PassivePathReport.h"

#include "kneesim/PassivePathRoughness.h"
#include "kneesim/Report.h"

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace kneesim {

void writePassivePathReport(const LaxitySuiteResults& r, const LaxityOptions& o, const std::string& outDir) {
    namespace fs = std::filesystem;
    fs::create_directories(outDir);
    const PassiveFlexionResult& p = r.passive;
    if (p.table.numRows() > 0) p.table.write((fs::path(outDir) / "passive_flexion.sto").string());
    const bool dynamic = o.passivePath == LaxityOptions::PassivePath::Dynamic;
    constexpr int kHalfWidth = 3;  // 7 samples: follows the cruciate handover, sees a sample-to-sample wiggle
    Report rep;
    rep.heading("Passive flexion path roughness");
    rep.pathFact("model", "Model", r.modelFile);
    rep.pathFact("study", "Study", r.studyFile);
    rep.fact("path", "Path", p.method);
    rep.fact("outcome", "Outcome", p.ok ? std::string("complete") : "FAILED: " + p.failure);
    rep.fact("wall_s", "Wall time", r.wallSeconds, "s", 3);
    rep.value("step_deg", o.passiveStep_deg);
    rep.value("window_samples", 2 * kHalfWidth + 1);
    rep.paragraph("Max residual from a local quadratic trend over " + std::to_string(2 * kHalfWidth + 1) +
                  " samples every " + formatSignificant(o.passiveStep_deg, 3) + " deg" +
                  (dynamic ? " (the flexing half, resampled)" : "") + ":");
    std::vector<std::vector<ReportCell>> rows;
    if (p.table.numRows() > 0) {
        const std::vector<double> flex = p.table.column("knee_flexion_deg");
        for (const char* c : {"knee_adduction_deg", "knee_internal_rotation_deg", "knee_tx_mm", "knee_ty_mm",
                              "knee_tz_mm", "patella_ty_mm"}) {
            std::vector<double> y = p.table.column(c);
            if (dynamic) y = resampleOnRisingBranch(flex, y, o.passiveStep_deg, o.passiveMaxFlexion_deg);
            if (int(y.size()) < 2 * kHalfWidth + 1) {
                rows.push_back({std::string(c), std::string("(too few samples)"), std::monostate{}});
                continue;
            }
            const Roughness g = measureRoughness(y, kHalfWidth);
            rows.push_back({std::string(c), g.maxResidual, g.atSample * o.passiveStep_deg});
        }
    }
    rep.table("roughness",
              {{"coordinate", "coordinate", "", 3},
               {"max_residual", "max residual", "", 3},
               {"at_flexion_deg", "at flexion", "deg", 3}},
              std::move(rows));
    rep.value("max_strain", p.maxStrain);
    rep.value("max_strain_bundle", p.maxStrainBundle);
    rep.value("max_strain_flexion_deg", p.maxStrainFlexion_deg);
    rep.paragraph("Max passive strain " + formatSignificant(p.maxStrain, 3) + " in " + p.maxStrainBundle + " at " +
                  formatSignificant(p.maxStrainFlexion_deg, 3) + " deg.");
    rep.write(outDir, "roughness");
}

}  // namespace kneesim
