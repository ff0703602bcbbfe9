#include "kneesim/LaxityReport.h"

#include "kneesim/Report.h"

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
// The JSON-only columns of one band check under `prefix` (quantity, value,
// band.{mean, spread, lower, upper, interpolated, source} when there is a
// band, verdict, known_outside), and their cells.
void addCheckColumns(std::vector<ReportColumn>& cols, const std::string& prefix) {
    for (const char* k : {"quantity", "value", "band.mean", "band.spread", "band.lower", "band.upper",
                          "band.interpolated", "band.source", "verdict", "known_outside"})
        cols.push_back({prefix + k, "", "", 3});
}
void addCheckCells(std::vector<ReportCell>& row, const BandCheck& c) {
    row.push_back(c.quantity);
    row.push_back(c.value);
    const auto band = [&](ReportCell v) { return c.hasBand ? v : ReportCell(ReportOmit{}); };
    row.push_back(band(c.band.mean));
    row.push_back(band(c.band.spread));
    row.push_back(band(c.band.lower()));
    row.push_back(band(c.band.upper()));
    row.push_back(band(c.band.interpolated));
    row.push_back(band(c.band.source));
    row.push_back(c.hasBand ? ReportCell(std::string(bandVerdictName(c.verdict))) : ReportCell(std::monostate{}));
    row.push_back(c.known.has_value());
}
// The same fields as JSON values of the report under `prefix` (the passive
// sweep's one check is not a table row).
void addCheckValues(Report& rep, const std::string& prefix, const BandCheck& c) {
    std::vector<ReportColumn> cols;
    addCheckColumns(cols, prefix);
    std::vector<ReportCell> cells;
    addCheckCells(cells, c);
    for (size_t k = 0; k < cols.size(); ++k) rep.value(cols[k].key, cells[k]);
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
    Report rep;
    rep.heading("Knee laxity suite");
    rep.pathFact("model", "Model", r.modelFile);
    rep.pathFact("study", "Study", r.studyFile);
    rep.fact("wall_seconds", "Wall time", r.wallSeconds, "s", 3);
    rep.value("notes", r.notes);
    rep.value("runs", r.runs);
    rep.value("failed_runs", r.failedRuns);
    rep.value("interrupted", r.outcome.interrupted);
    std::string notes;
    for (const auto& n : r.notes) notes += (notes.empty() ? "- " : "\n- ") + n;
    if (!notes.empty()) rep.paragraph(notes);
    if (r.outcome.interrupted)
        rep.paragraph("**INTERRUPTED:** the results below are the runs completed before the stop.");
    std::string removed;
    for (const auto& b : r.removedByConditions) removed += (removed.empty() ? "" : ", ") + b;
    rep.paragraph("Conditions (seed Chapter 3): gravity off, " +
                  (removed.empty() ? std::string("no bundle") : removed) +
                  " removed, vastii passive, femur fixed; loads fixed in the femur frame; displacements relative to "
                  "the zero-load (neutral) equilibrium.");

    for (LaxityTest test : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus}) {
        bool any = false;
        for (const auto& c : r.curves) any |= c.test == test;
        if (!any) continue;
        loadTestTable(test, r).write(
            (fs::path(outDir) / (std::string("laxity_") + laxityTestName(test) + ".sto")).string());
        const std::string du = laxityUnits(test).second;
        const bool ap = test == LaxityTest::AnteriorPosterior;
        std::vector<ReportColumn> cols = {
            {"flexion_deg", "flexion", "deg", 3}, {"ok", "", "", 3}, {"converged", "", "", 3}, {"failure", "", "", 3}};
        for (int dir : {+1, -1}) {
            const std::string d = directionWord(test, dir);
            cols.push_back({d + ".displacement_" + du, d, du, 3});
            cols.push_back({"", "band", "", 3});
            cols.push_back({"", "vs band", "", 3});
            cols.push_back({d + ".primary_restraint", "primary restraint", "", 3});
            addCheckColumns(cols, d + ".literature.");
        }
        cols.push_back({"coupled_rotation_at_positive_peak_deg", "coupled rotation at + peak", "deg", 3});
        if (ap) {
            cols.push_back({"", "literature (+ internal)", "", 3});
            cols.push_back({"", "vs band", "", 3});
            addCheckColumns(cols, "coupled_rotation.");
            cols.push_back({"coupled_rotation.literature_sign", "", "", 3});
        }
        cols.push_back({"", "converged", "", 3});
        std::vector<std::vector<ReportCell>> rows;
        for (const auto& c : r.curves) {
            if (c.test != test) continue;
            // "ok" is kept for readers of earlier summaries: "converged".
            std::vector<ReportCell> row = {c.flexion_deg, c.ok, c.ok,
                                           c.ok ? ReportCell(ReportOmit{}) : ReportCell(c.failure)};
            for (int dir : {+1, -1}) {
                const BandCheck chk = checkAgainstBand(r.literature, laxityQuantityName(laxityTestName(test), dir),
                                                       c.flexion_deg, displacementAlongLoad(c, dir));
                row.push_back(c.peakDisplacement(dir));
                row.push_back(bandText(chk, dir));
                row.push_back(verdictText(chk));
                row.push_back(c.primaryRestraint(dir, r.bundles));
                addCheckCells(row, chk);
            }
            row.push_back(c.steps.empty() ? NAN : c.steps.back().coupledRotation_deg);
            if (ap) {
                const BandCheck chk = coupledCheck(r, c);
                row.push_back(bandText(chk, +1));
                row.push_back(verdictText(chk));
                addCheckCells(row, chk);
                row.push_back(std::string("internal"));
            }
            row.push_back(c.ok ? std::string("yes") : "NO: " + c.failure);
            rows.push_back(std::move(row));
        }
        rep.heading(ap                                     ? "Anterior/posterior force"
                    : test == LaxityTest::InternalExternal ? "Internal/external torque"
                                                           : "Varus/valgus torque",
                    2);
        rep.table(laxityTestName(test), std::move(cols), std::move(rows));
    }
    if (r.ranPassive) {
        const PassiveFlexionResult& p = r.passive;
        if (p.table.numRows() > 0) p.table.write((fs::path(outDir) / "passive_flexion.sto").string());
        rep.value("passive.ok", p.ok);
        if (!p.ok) rep.value("passive.failure", p.failure);
        rep.value("passive.max_strain", p.maxStrain);
        rep.value("passive.max_strain_bundle", p.maxStrainBundle);
        rep.value("passive.max_strain_flexion_deg", p.maxStrainFlexion_deg);
        rep.value("passive.acl_tracked_attachment", p.aclPointBundle);
        rep.value("passive.method", p.method);
        const BandCheck strain =
            checkAgainstBand(r.literature, kPassiveMaxStrain, r.passiveMaxFlexion_deg, p.maxStrain);
        if (p.ok) addCheckValues(rep, "passive.max_strain_literature.", strain);
        rep.heading("Passive flexion", 2);
        rep.paragraph((p.ok ? "" : "FAILED: " + p.failure + "\n\n") +
                      (p.method.empty() ? std::string() : "Path: " + p.method + ". ") + "Maximum strain " +
                      formatSignificant(100 * p.maxStrain, 3) + " % in " + p.maxStrainBundle + " at " +
                      formatSignificant(p.maxStrainFlexion_deg, 3) + " deg flexion (seed: 12 % in pPCL" +
                      (p.ok && strain.hasBand ? "; band " + fmt2(100 * strain.band.lower()) + " .. " +
                                                    fmt2(100 * strain.band.upper()) + " %: " + verdictText(strain)
                                              : std::string()) +
                      "). Tracked ACL point: tibial attachment of " + p.aclPointBundle + ".");
    }
    const std::vector<BandCheck> checks = laxityBandChecks(r);
    int outside = 0, stale = 0;
    for (const BandCheck& c : checks) {
        outside += c.hasBand && c.verdict != BandVerdict::InBand;
        stale += c.hasBand && !c.listingHolds();
    }
    rep.value("literature", r.literature.file);
    rep.value("outside_band", outside);
    rep.value("known_outside_list_stale", stale);
    rep.heading("Against the literature", 2);
    rep.paragraph("Bands of intact cadaver knees: `" + displayPath(r.literature.file, outDir) +
                  "` (each band's source there; a knee with bundles removed is still compared with the intact "
                  "bands). " +
                  std::to_string(outside) + " of " + std::to_string(checks.size()) + " values outside their band; " +
                  std::to_string(stale) + " differ from its known_outside list" +
                  (stale ? " (update it: the list below is this run's, ready to paste)" : "") + ".");
    const std::string paste = knownOutsideToml(checks);
    if (!paste.empty()) rep.paragraph("```toml\n" + paste + "```");
    rep.write(outDir);
}

}  // namespace kneesim
