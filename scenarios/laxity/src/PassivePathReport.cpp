#include "kneesim/PassivePathReport.h"

#include "kneesim/PassivePathRoughness.h"

#include <filesystem>
#include <sstream>

namespace kneesim {

void writePassivePathReport(const LaxitySuiteResults& r, const LaxityOptions& o, const std::string& outDir) {
    namespace fs = std::filesystem;
    fs::create_directories(outDir);
    const PassiveFlexionResult& p = r.passive;
    if (p.table.numRows() > 0) p.table.write((fs::path(outDir) / "passive_flexion.sto").string());
    const bool dynamic = o.passivePath == LaxityOptions::PassivePath::Dynamic;
    constexpr int kHalfWidth = 3;  // 7 samples: follows the cruciate handover, sees a sample-to-sample wiggle
    std::ostringstream md;
    md << "# Passive flexion path roughness\n\n"
       << "Model " << r.modelFile << " (study " << r.studyFile << "); path: " << p.method << "; "
       << (p.ok ? "complete" : "FAILED: " + p.failure) << "; wall " << r.wallSeconds << " s.\n"
       << "Max residual from a local quadratic trend over " << 2 * kHalfWidth + 1 << " samples every "
       << o.passiveStep_deg << " deg" << (dynamic ? " (the flexing half, resampled)" : "") << ":\n\n"
       << "| coordinate | max residual | at flexion (deg) |\n|---|---|---|\n";
    if (p.table.numRows() > 0) {
        const std::vector<double> flex = p.table.column("knee_flexion_deg");
        for (const char* c : {"knee_adduction_deg", "knee_internal_rotation_deg", "knee_tx_mm", "knee_ty_mm",
                              "knee_tz_mm", "patella_ty_mm"}) {
            std::vector<double> y = p.table.column(c);
            if (dynamic) y = resampleOnRisingBranch(flex, y, o.passiveStep_deg, o.passiveMaxFlexion_deg);
            if (int(y.size()) < 2 * kHalfWidth + 1) {
                md << "| " << c << " | (too few samples) | |\n";
                continue;
            }
            const Roughness g = measureRoughness(y, kHalfWidth);
            md << "| " << c << " | " << g.maxResidual << " | " << g.atSample * o.passiveStep_deg << " |\n";
        }
    }
    md << "\nMax passive strain " << p.maxStrain << " in " << p.maxStrainBundle << " at " << p.maxStrainFlexion_deg
       << " deg.\n";
    writeTextFileAtomically((fs::path(outDir) / "roughness.md").string(), md.str());
}

}  // namespace kneesim
