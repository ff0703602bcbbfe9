#include "kneesim/LaxityReport.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace kneesim {

std::pair<std::string, std::string> laxityUnits(LaxityTest t) {
    switch (t) {
        case LaxityTest::AnteriorPosterior:
            return {"N", "mm"};
        case LaxityTest::InternalExternal:
            return {"N m", "deg"};
        case LaxityTest::VarusValgus:
            return {"N m", "deg"};
        default:
            return {"", ""};
    }
}

namespace {
const char* directionWord(LaxityTest t, int dir) {
    switch (t) {
        case LaxityTest::AnteriorPosterior:
            return dir > 0 ? "anterior" : "posterior";
        case LaxityTest::InternalExternal:
            return dir > 0 ? "internal" : "external";
        case LaxityTest::VarusValgus:
            return dir > 0 ? "varus" : "valgus";
        default:
            return "";
    }
}
nlohmann::json numberOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
}  // namespace

StoTable loadTestTable(LaxityTest test, const LaxitySuiteResults& r) {
    auto [loadUnit, dispUnit] = laxityUnits(test);
    std::string lu = test == LaxityTest::AnteriorPosterior ? "N" : "Nm";
    std::vector<std::string> labels = {"flexion_deg",          "load_" + lu,         "displacement_" + dispUnit,
                                       "coupled_rotation_deg", "knee_adduction_deg", "knee_internal_rotation_deg",
                                       "knee_tx_mm",           "knee_ty_mm",         "knee_tz_mm",
                                       "patella_ty_mm",        "converged",          "residual"};
    for (const auto& b : r.bundles) labels.push_back(b + "_" + lu);
    labels.push_back("contact_" + lu);
    StoTable t(std::string("laxity_") + laxityTestName(test), labels);
    int row = 0;
    for (const LoadCurve& c : r.curves) {
        if (c.test != test) continue;
        for (const LoadStep& s : c.steps) {
            std::vector<double> v = {c.flexion_deg,
                                     s.load,
                                     s.displacement,
                                     s.coupledRotation_deg,
                                     s.coordinates.adduction_rad * 180 / M_PI,
                                     s.coordinates.internalRotation_rad * 180 / M_PI,
                                     1000 * s.coordinates.translation_m[0],
                                     1000 * s.coordinates.translation_m[1],
                                     1000 * s.coordinates.translation_m[2],
                                     1000 * s.patellaTy_m,
                                     s.converged ? 1.0 : 0.0,
                                     s.residual};
            for (size_t i = 0; i < r.bundles.size(); ++i)
                v.push_back(i < s.bundleComponent.size() ? s.bundleComponent[i] : 0.0);
            v.push_back(s.contactComponent);
            t.appendRow(row++, v);
        }
    }
    return t;
}

double displacementAlongLoad(const LoadCurve& c, int direction) {
    return direction * c.peakDisplacement(direction);
}

namespace {
/// The passive sweep's band: the largest strain of any bundle over the sweep.
constexpr const char* kPassiveMaxStrain = "passive_max_strain";

std::string fmt2(double v) {
    if (!std::isfinite(v)) return "n/a";
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}
/// "1.50 .. 4.50" in the displayed sign (the - direction is shown negative).
std::string bandText(const BandCheck& c, int direction) {
    if (!c.hasBand) return "no band";
    const double lo = direction > 0 ? c.band.lower() : -c.band.upper();
    const double hi = direction > 0 ? c.band.upper() : -c.band.lower();
    return fmt2(lo) + " .. " + fmt2(hi) + (c.band.interpolated ? " (interp.)" : "");
}
std::string verdictText(const BandCheck& c) {
    if (!c.hasBand) return "no band";
    std::string v = bandVerdictName(c.verdict);
    if (c.known && c.verdict != BandVerdict::InBand) v += " (known)";
    if (c.known && c.verdict == BandVerdict::InBand) v += " (listed as outside: update known_outside)";
    return v;
}
nlohmann::json bandJson(const BandCheck& c) {
    nlohmann::json b;
    if (!c.hasBand) return b;
    b["mean"] = c.band.mean;
    b["spread"] = c.band.spread;
    b["lower"] = c.band.lower();
    b["upper"] = c.band.upper();
    b["interpolated"] = c.band.interpolated;
    b["source"] = c.band.source;
    return b;
}
nlohmann::json checkJson(const BandCheck& c) {
    nlohmann::json j;
    j["quantity"] = c.quantity;
    j["value"] = numberOrNull(c.value);
    j["band"] = bandJson(c);
    j["verdict"] = c.hasBand ? nlohmann::json(bandVerdictName(c.verdict)) : nlohmann::json();
    j["known_outside"] = c.known.has_value();
    return j;
}
BandCheck coupledCheck(const LaxitySuiteResults& r, const LoadCurve& c) {
    const double coupled = c.steps.empty() || c.steps.back().load <= 0 ? NAN : c.steps.back().coupledRotation_deg;
    return checkAgainstBand(r.literature, kApCoupledRotation, c.flexion_deg, coupled);
}
}  // namespace

std::vector<BandCheck> laxityBandChecks(const LaxitySuiteResults& r) {
    std::vector<BandCheck> out;
    for (LaxityTest test : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus})
        for (const LoadCurve& c : r.curves) {
            if (c.test != test) continue;
            for (int dir : {+1, -1})
                out.push_back(checkAgainstBand(r.literature, laxityQuantityName(laxityTestName(test), dir),
                                               c.flexion_deg, displacementAlongLoad(c, dir)));
            if (test == LaxityTest::AnteriorPosterior) out.push_back(coupledCheck(r, c));
        }
    if (r.ranPassive && r.passive.ok)
        out.push_back(checkAgainstBand(r.literature, kPassiveMaxStrain, r.passiveMaxFlexion_deg, r.passive.maxStrain));
    return out;
}

void writeLaxityReport(const LaxitySuiteResults& r, const std::string& outDir) {
    namespace fs = std::filesystem;
    fs::create_directories(outDir);
    nlohmann::json j;
    j["model"] = r.modelFile;
    j["wall_seconds"] = r.wallSeconds;
    j["study"] = r.studyFile;
    j["notes"] = r.notes;
    j["runs"] = r.runs;
    j["failed_runs"] = r.failedRuns;
    j["interrupted"] = r.outcome.interrupted;
    std::ostringstream md;
    md << std::fixed << std::setprecision(2);
    md << "# Knee laxity suite\n\nModel: `" << r.modelFile << "`  \nWall time: " << r.wallSeconds << " s\n\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
    if (r.outcome.interrupted) md << "\n**INTERRUPTED:** the results below are the runs completed before the stop.\n";
    std::string removed;
    for (const auto& b : r.removedByConditions) removed += (removed.empty() ? "" : ", ") + b;
    md << "\nConditions (seed Chapter 3): gravity off, " << (removed.empty() ? "no bundle" : removed)
       << " removed, vastii passive, femur fixed; loads fixed in "
          "the femur frame; displacements relative to the zero-load (neutral) equilibrium.\n";

    for (LaxityTest test : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus}) {
        bool any = false;
        for (const auto& c : r.curves) any |= c.test == test;
        if (!any) continue;
        loadTestTable(test, r).write(
            (fs::path(outDir) / (std::string("laxity_") + laxityTestName(test) + ".sto")).string());
        auto [lu, du] = laxityUnits(test);
        nlohmann::json jt = nlohmann::json::array();
        const bool ap = test == LaxityTest::AnteriorPosterior;
        md << "\n## "
           << (ap                                     ? "Anterior/posterior force"
               : test == LaxityTest::InternalExternal ? "Internal/external torque"
                                                      : "Varus/valgus torque")
           << "\n\n| flexion (deg) | " << directionWord(test, +1) << " (" << du << ") | band | vs band | "
           << "primary restraint | " << directionWord(test, -1) << " (" << du << ") | band | vs band | "
           << "primary restraint | coupled rotation at + peak (deg) |"
           << (ap ? " literature (+ internal) | vs band |" : "") << " converged |\n"
           << "|---|---|---|---|---|---|---|---|---|---|" << (ap ? "---|---|" : "") << "---|\n";
        for (const auto& c : r.curves) {
            if (c.test != test) continue;
            nlohmann::json e;
            e["flexion_deg"] = c.flexion_deg;
            e["ok"] = c.ok;  // kept for readers of earlier summaries: "converged"
            e["converged"] = c.ok;
            if (!c.ok) e["failure"] = c.failure;
            md << "| " << fmt2(c.flexion_deg);
            for (int dir : {+1, -1}) {
                const BandCheck chk = checkAgainstBand(r.literature, laxityQuantityName(laxityTestName(test), dir),
                                                       c.flexion_deg, displacementAlongLoad(c, dir));
                nlohmann::json d;
                d["displacement_" + du] = numberOrNull(c.peakDisplacement(dir));
                d["primary_restraint"] = c.primaryRestraint(dir, r.bundles);
                d["literature"] = checkJson(chk);
                e[directionWord(test, dir)] = d;
                md << " | " << fmt2(c.peakDisplacement(dir)) << " | " << bandText(chk, dir) << " | " << verdictText(chk)
                   << " | " << c.primaryRestraint(dir, r.bundles);
            }
            double coupled = c.steps.empty() ? NAN : c.steps.back().coupledRotation_deg;
            e["coupled_rotation_at_positive_peak_deg"] = numberOrNull(coupled);
            md << " | " << fmt2(coupled);
            if (ap) {
                const BandCheck chk = coupledCheck(r, c);
                nlohmann::json cj = checkJson(chk);
                cj["literature_sign"] = "internal";
                e["coupled_rotation"] = cj;
                md << " | " << bandText(chk, +1) << " | " << verdictText(chk);
            }
            md << " | " << (c.ok ? "yes" : "NO: " + c.failure) << " |\n";
            jt.push_back(e);
        }
        j[laxityTestName(test)] = jt;
    }
    if (r.ranPassive) {
        const PassiveFlexionResult& p = r.passive;
        if (p.table.numRows() > 0) p.table.write((fs::path(outDir) / "passive_flexion.sto").string());
        nlohmann::json jp;
        jp["ok"] = p.ok;
        if (!p.ok) jp["failure"] = p.failure;
        jp["max_strain"] = p.maxStrain;
        jp["max_strain_bundle"] = p.maxStrainBundle;
        jp["max_strain_flexion_deg"] = p.maxStrainFlexion_deg;
        jp["acl_tracked_attachment"] = p.aclPointBundle;
        jp["method"] = p.method;
        const BandCheck strain =
            checkAgainstBand(r.literature, kPassiveMaxStrain, r.passiveMaxFlexion_deg, p.maxStrain);
        if (p.ok) jp["max_strain_literature"] = checkJson(strain);
        j["passive"] = jp;
        md << "\n## Passive flexion\n\n"
           << (p.ok ? "" : "FAILED: " + p.failure + "\n\n") << (p.method.empty() ? "" : "Path: " + p.method + ". ")
           << "Maximum strain " << 100 * p.maxStrain << " % in " << p.maxStrainBundle << " at "
           << p.maxStrainFlexion_deg << " deg flexion (seed: 12 % in pPCL"
           << (p.ok && strain.hasBand ? "; band " + fmt2(100 * strain.band.lower()) + " .. " +
                                            fmt2(100 * strain.band.upper()) + " %: " + verdictText(strain)
                                      : std::string())
           << "). Tracked ACL point: tibial attachment of " << p.aclPointBundle << ".\n";
    }
    const std::vector<BandCheck> checks = laxityBandChecks(r);
    int outside = 0, stale = 0;
    for (const BandCheck& c : checks) {
        outside += c.hasBand && c.verdict != BandVerdict::InBand;
        stale += c.hasBand && !c.listingHolds();
    }
    j["literature"] = r.literature.file;
    j["outside_band"] = outside;
    j["known_outside_list_stale"] = stale;
    md << "\n## Against the literature\n\nBands of intact cadaver knees: `" << r.literature.file
       << "` (each band's source there; a knee with bundles removed is still compared with the intact bands). "
       << outside << " of " << checks.size() << " values outside their band; " << stale
       << " differ from its known_outside list"
       << (stale ? " (update it: the list below is this run's, ready to paste)" : "") << ".\n";
    const std::string paste = knownOutsideToml(checks);
    if (!paste.empty()) md << "\n```toml\n" << paste << "```\n";
    writeTextFileAtomically((fs::path(outDir) / "summary.json").string(), j.dump(2) + "\n");
    writeTextFileAtomically((fs::path(outDir) / "summary.md").string(), md.str());
}

}  // namespace kneesim
