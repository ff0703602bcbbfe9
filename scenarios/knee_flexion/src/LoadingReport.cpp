#include "kneesim/LoadingReport.h"

#include "ModelChangesJson.h"
#include "ReportFormat.h"

#include "kneesim/PressureMaps.h"
#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

namespace kneesim {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::fmt;
using detail::num;

void writeSeries(const LoadingAnalysis& a, const std::string& path) {
    StoTable t("filtered_kinematics",
               {"knee_flexion", "anterior_tibia_translation_mm", "internal_rotation", "superior_patella_translation_mm",
                "quadriceps_activation"},
               /*inDegrees=*/true);
    for (size_t i = 0; i < a.time_s.size(); ++i)
        t.appendRow(a.time_s[i], {a.flexion_deg[i], 1000 * a.anterior_m[i], a.internalRotation_deg[i],
                                  1000 * a.superiorPatella_m[i], a.quadriceps[i]});
    t.write(path);
}

void writeAxes(const LoadingAnalysis& a, const std::string& path) {
    // Time column: the step's middle. Positions in mm, angles in deg.
    StoTable t("helical_axes",
               {"direction", "from_flexion", "to_flexion", "mid_flexion", "defined", "n_x", "n_y", "n_z", "point_x_mm",
                "point_y_mm", "point_z_mm", "xy_intersection", "intersection_x_mm", "intersection_y_mm", "rotation",
                "translation_mm", "pt_moment_arm_mm"},
               /*inDegrees=*/true);
    const double deg = 180 / SimTK::Pi;
    for (const LoadingHelicalStep& h : a.axes) {
        const FiniteHelicalAxis& x = h.step.axis;
        t.appendRow(h.midTime_s, {double(h.step.direction), h.step.fromAngle_rad * deg, h.step.toAngle_rad * deg,
                                  h.midFlexion_deg, x.defined ? 1.0 : 0.0, x.direction[0], x.direction[1],
                                  x.direction[2], 1000 * x.point_m[0], 1000 * x.point_m[1], 1000 * x.point_m[2],
                                  h.hasIntersection ? 1.0 : 0.0, h.hasIntersection ? 1000 * h.intersection_m[0] : kNaN,
                                  h.hasIntersection ? 1000 * h.intersection_m[1] : kNaN, x.angle_rad * deg,
                                  1000 * x.translation_m, 1000 * h.ptMomentArm_m});
    }
    t.write(path);
}

// Contact pressure maps (PressureMaps.h) at the condition's key instants, over
// the analysed span: peak knee flexion and peak total contact force. From the
// states.sto just written, re-posing the run's own model (its contact).
std::vector<PressureMapRecord> writeConditionPressureMaps(const LoadingStudy& study, const LoadingConditionResult& r,
                                                          const std::string& dir) {
    const std::string statesPath = (fs::path(dir) / "states.sto").string();
    if (!r.run.model || !r.run.model->contact() || !fs::exists(statesPath)) return {};
    const StoTable states = readStoFile(statesPath);
    if (states.numRows() == 0) return {};
    StatesReplay replay(*r.run.model, states, statesPath);
    const double from = std::min(study.analysis.from_s, replay.time(replay.numRows() - 1));
    const double to = replay.time(replay.numRows() - 1);
    std::vector<PressureMapInstant> instants{flexionPeak(replay, from, to)};
    for (const PressureMapInstant& p : contactForcePeaks(replay, from, to))
        if (p.label == "peak_total") instants.push_back(p);
    return writePressureMaps(replay, instants, (fs::path(dir) / "pressure_maps").string());
}

double excursion(const PostureMeans& ext, const PostureMeans& flex, double PostureMeans::*m) {
    return ext.*m - flex.*m;  // the seed's "extended measure minus flexed measure"
}

}  // namespace

void writeLoadingCondition(const LoadingStudy& study, const LoadingConditionResult& r, const std::string& dir,
                           bool allTables) {
    fs::create_directories(dir);
    if (allTables)
        r.run.recorder->write(dir);
    else
        r.run.recorder->write((fs::path(dir) / "cmc").string());
    const std::vector<PressureMapRecord> maps =
        allTables ? writeConditionPressureMaps(study, r, dir) : std::vector<PressureMapRecord>{};
    const LoadingAnalysis& a = r.analysis;
    if (a.analysed) {
        writeSeries(a, (fs::path(dir) / "filtered_kinematics.sto").string());
        writeAxes(a, (fs::path(dir) / "helical_axes.sto").string());
    }
    const double perSim = r.run.simulated_s > 0 ? r.run.wall_s / r.run.simulated_s : kNaN;
    const double cpuPerSim = r.run.simulated_s > 0 ? r.cpuInWindows_s / r.run.simulated_s : kNaN;
    Report rep;
    rep.heading("Loading condition: " + r.condition);
    rep.value("condition", r.condition);
    rep.pathFact("study", "Study", study.studyFile);
    rep.pathFact("model", "Model", study.flexion.modelFile);
    detail::addModelChanges(rep, r.modelChanges);
    rep.fact("simulated_s", "Simulated", r.run.simulated_s, "s", 4);
    rep.fact("wall_s", "Wall time", r.run.wall_s, "s", 3);
    rep.fact("wall_s_per_simulated_s", "Wall-s per simulated s", perSim, "", 3);
    rep.value("cpu_s_in_windows", r.cpuInWindows_s);
    rep.fact("cpu_s_per_simulated_s", "CPU-s per simulated s in the CMC windows", cpuPerSim, "", 3);
    rep.value("failed", r.run.outcome.failed);
    rep.value("interrupted", r.run.outcome.interrupted);
    if (r.run.outcome.failed) {
        rep.paragraph("**FAILED:** " + r.run.outcome.failure.cause);
        rep.value("failure", r.run.outcome.failure.cause);
    }
    for (const std::string& w : r.analysisWarnings) rep.paragraph("Warning: " + w);
    rep.value("analysed", a.analysed);
    rep.value("analysis_warnings", r.analysisWarnings);
    // The JSON keeps one object per posture; the Markdown shows them as a table.
    for (const auto& [name, p] : {std::pair{"extended", &a.extended}, std::pair{"flexed", &a.flexed}}) {
        const std::string k = name;
        rep.value(k + ".samples", p->samples);
        rep.value(k + ".anterior_tibia_mm", 1000 * p->anterior_m);
        rep.value(k + ".internal_rotation_deg", p->internalRotation_deg);
        rep.value(k + ".superior_patella_mm", 1000 * p->superiorPatella_m);
    }
    const std::string event = study.condition(r.condition).quadricepsEvent;
    rep.value("quadriceps.peak_activation", a.quadricepsPeak);
    rep.value("quadriceps.peak_s", a.quadricepsPeak_s);
    rep.value("quadriceps.event", event);
    rep.value("quadriceps.event_s", a.quadricepsEvent_s);
    rep.value("quadriceps.lead_s", a.quadricepsLead_s);
    if (a.analysed) {
        std::vector<std::vector<ReportCell>> rows;
        for (const auto& [name, p] : {std::pair{"extended", &a.extended}, std::pair{"flexed", &a.flexed}})
            rows.push_back({std::string(name), 1000 * p->anterior_m, p->internalRotation_deg,
                            1000 * p->superiorPatella_m, std::to_string(p->samples)});
        rep.table("",
                  {{"posture", "posture", "", 3},
                   {"anterior_tibia_mm", "anterior tibia", "mm", 3},
                   {"internal_rotation_deg", "internal rotation", "deg", 3},
                   {"superior_patella_mm", "superior patella", "mm", 3},
                   {"samples", "samples", "", 3}},
                  std::move(rows));
        rep.paragraph("Quadriceps mean activation peaks at " + formatSignificant(a.quadricepsPeak, 3) +
                      " at t = " + formatSignificant(a.quadricepsPeak_s, 3) + " s; nearest peak " + event +
                      " at t = " + formatSignificant(a.quadricepsEvent_s, 3) + " s (lead " +
                      formatSignificant(a.quadricepsLead_s, 2) + " s)");
    }
    std::vector<std::vector<ReportCell>> mapRows;
    for (const PressureMapRecord& m : maps)
        mapRows.push_back(
            {m.instant.label, m.instant.reason, m.instant.time_s, m.totalForce_N, "pressure_maps/" + m.csvFile});
    // JSON only (the Markdown's section below lists them for people).
    rep.jsonRows("pressure_maps", {"label", "reason", "time_s", "total_force_N", "file"}, std::move(mapRows));
    std::vector<std::vector<ReportCell>> tracking;
    if (r.run.recorder->numWindows() > 0)
        for (const CmcTrackingSummary& t : r.run.recorder->summarize(study.analysis.from_s))
            tracking.push_back({t.coordinate, t.meanAbsError, t.maxAbsError, t.maxAbsReserve});
    rep.jsonRows("tracking", {"coordinate", "mean_abs_error", "max_abs_error", "max_abs_reserve"}, std::move(tracking));
    if (allTables) addPressureMapsSection(rep, maps, "pressure_maps");
    rep.write(dir);
}

LoadingComparison compareLoading(const LoadingStudy& study, const LoadingConditionResult& b,
                                 const LoadingConditionResult& c) {
    LoadingComparison out;
    out.baseline = b.condition;
    out.contrast = c.condition;
    const LoadingAnalysis& A = b.analysis;
    const LoadingAnalysis& C = c.analysis;
    const bool ok = A.analysed && C.analysed;
    auto row = [&](const std::string& key, const std::string& what, const std::string& unit, double v) {
        out.rows.push_back({key, what, unit, ok ? v : kNaN});
    };
    const std::string diff = " (" + c.condition + " - " + b.condition + ")";
    row("anterior_tibia_flexed", "anterior tibia translation, flexed" + diff, "mm",
        1000 * (C.flexed.anterior_m - A.flexed.anterior_m));
    row("superior_patella_flexed", "superior patella translation, flexed" + diff, "mm",
        1000 * (C.flexed.superiorPatella_m - A.flexed.superiorPatella_m));
    // Excursion reductions: |excursion| under the baseline minus under the contrast.
    row("anterior_tibia_excursion_reduction", "anterior tibia excursion reduction under " + c.condition, "mm",
        1000 * (std::abs(excursion(A.extended, A.flexed, &PostureMeans::anterior_m)) -
                std::abs(excursion(C.extended, C.flexed, &PostureMeans::anterior_m))));
    row("superior_patella_excursion_reduction", "superior patella excursion reduction under " + c.condition, "mm",
        1000 * (std::abs(excursion(A.extended, A.flexed, &PostureMeans::superiorPatella_m)) -
                std::abs(excursion(C.extended, C.flexed, &PostureMeans::superiorPatella_m))));

    // Helical steps matched by direction and starting level.
    std::map<std::pair<int, long>, const LoadingHelicalStep*> baseSteps;
    for (const LoadingHelicalStep& h : A.axes)
        baseSteps.emplace(std::make_pair(h.step.direction, std::lround(h.step.fromAngle_rad * 1800 / SimTK::Pi)), &h);
    double maxMaReduction = kNaN, maxSuperior = kNaN, anteriorAtMax = kNaN;
    int maSteps = 0, maSmaller = 0;
    for (const LoadingHelicalStep& h : C.axes) {
        const auto it =
            baseSteps.find(std::make_pair(h.step.direction, std::lround(h.step.fromAngle_rad * 1800 / SimTK::Pi)));
        if (it == baseSteps.end()) continue;
        const LoadingHelicalStep& g = *it->second;
        const bool flexed = h.midFlexion_deg >= study.analysis.flexedBand_deg[0] &&
                            h.midFlexion_deg <= study.analysis.flexedBand_deg[1];
        if (flexed && std::isfinite(h.ptMomentArm_m) && std::isfinite(g.ptMomentArm_m)) {
            const double red = g.ptMomentArm_m - h.ptMomentArm_m;
            ++maSteps;
            if (red > 0) ++maSmaller;
            if (!(red <= maxMaReduction)) maxMaReduction = red;
        }
        if (h.hasIntersection && g.hasIntersection) {
            const double sup = g.intersection_m[1] - h.intersection_m[1];
            if (!(std::abs(sup) <= std::abs(maxSuperior))) {
                maxSuperior = sup;
                anteriorAtMax = g.intersection_m[0] - h.intersection_m[0];
            }
        }
    }
    row("pt_moment_arm_reduction_flexed", "largest PT moment arm reduction under " + c.condition + ", flexed", "mm",
        1000 * maxMaReduction);
    row("baseline_fha_superior_shift", b.condition + " FHA superior shift (largest, xy-plane intersection)", "mm",
        1000 * maxSuperior);
    row("baseline_fha_anterior_shift", b.condition + " FHA anterior shift at that step (+ anterior)", "mm",
        1000 * anteriorAtMax);
    row("internal_rotation_flexed", "internal rotation, flexed" + diff, "deg",
        C.flexed.internalRotation_deg - A.flexed.internalRotation_deg);
    row("internal_rotation_extended", "internal rotation, extended" + diff, "deg",
        C.extended.internalRotation_deg - A.extended.internalRotation_deg);

    // The seed's findings (Figure 34 and the chapter's text), with the study file's
    // thresholds ([findings]).
    const LoadingFindings& f = study.findings;
    const double ant = out.rows[0].kneesim, pat = out.rows[1].kneesim;
    out.checks.push_back({"anterior tibia translation, flexed" + diff + " in " + fmt(f.anteriorTibiaFlexed_mm[0], 1) +
                              " to " + fmt(f.anteriorTibiaFlexed_mm[1], 1) + " mm",
                          ant >= f.anteriorTibiaFlexed_mm[0] && ant <= f.anteriorTibiaFlexed_mm[1], fmt(ant) + " mm"});
    out.checks.push_back({"PT moment arm smaller under " + c.condition + " in flexed postures",
                          maSteps > 0 && maSmaller >= f.ptMomentArmSmallerFraction * maSteps,
                          std::to_string(maSmaller) + " of " + std::to_string(maSteps) + " flexed steps smaller"});
    out.checks.push_back({"superior patella translation greater under " + c.condition + " in flexed postures",
                          pat > f.superiorPatellaFlexedAbove_mm, fmt(pat) + " mm"});
    for (const LoadingConditionResult* r : {&b, &c}) {
        const LoadingCondition& lc = study.condition(r->condition);
        const double lead = r->analysis.quadricepsLead_s;
        // "Slightly": within the study's fraction of a cycle of the event, on the seed's side.
        const double window_s = f.quadricepsLeadMax_cycles / study.flexion.task.frequency_Hz;
        const bool pass = r->analysis.analysed && std::isfinite(lead) && lead * lc.expectedQuadricepsSide > 0 &&
                          std::abs(lead) < window_s;
        out.checks.push_back({r->condition + ": quadriceps peak slightly " +
                                  (lc.expectedQuadricepsSide < 0 ? "before" : "after") + " peak " + lc.quadricepsEvent,
                              pass, "peak - event = " + fmt(lead) + " s"});
    }
    return out;
}

void writeLoadingComparison(const LoadingStudy& study, const LoadingComparison& cmp,
                            const std::vector<const LoadingConditionResult*>& runs, const std::string& dir) {
    fs::create_directories(dir);
    const LoadingAnalysisOptions& an = study.analysis;
    Report rep;
    rep.heading("Loading study: " + cmp.contrast + " minus " + cmp.baseline);
    rep.pathFact("model", "Model", study.flexion.modelFile);
    rep.pathFact("study", "Study", study.studyFile);
    rep.value("baseline", cmp.baseline);
    rep.value("contrast", cmp.contrast);
    rep.paragraph("Analysed from t = " + formatSignificant(an.from_s, 3) + " s; extended " +
                  formatSignificant(an.extendedBand_deg[0], 3) + "-" + formatSignificant(an.extendedBand_deg[1], 3) +
                  " deg, flexed " + formatSignificant(an.flexedBand_deg[0], 3) + "-" +
                  formatSignificant(an.flexedBand_deg[1], 3) + " deg of flexion; kinematics low-passed at " +
                  formatSignificant(an.lowPass_Hz, 3) + " Hz (order " + std::to_string(an.filterOrder) + ", zero lag)");
    std::vector<std::vector<ReportCell>> runRows;
    for (const LoadingConditionResult* r : runs) {
        const double perSim = r->run.simulated_s > 0 ? r->run.wall_s / r->run.simulated_s : kNaN;
        const double cpuPerSim = r->run.simulated_s > 0 ? r->cpuInWindows_s / r->run.simulated_s : kNaN;
        const std::string outcome = r->run.outcome.failed        ? "failed: " + r->run.outcome.failure.cause
                                    : r->run.outcome.interrupted ? "interrupted"
                                                                 : "completed";
        runRows.push_back({r->condition, r->run.simulated_s, r->run.wall_s, perSim, cpuPerSim, outcome});
    }
    rep.table("runs",
              {{"condition", "condition", "", 3},
               {"simulated_s", "simulated", "s", 4},
               {"wall_s", "wall", "s", 3},
               {"wall_s_per_simulated_s", "wall-s per simulated s", "", 3},
               {"cpu_s_per_simulated_s", "CPU-s per simulated s (CMC windows)", "", 3},
               {"outcome", "outcome", "", 3}},
              std::move(runRows));
    std::vector<std::vector<ReportCell>> rows;
    for (const LoadingComparisonRow& r : cmp.rows) {
        const auto ref = study.reference.find(r.key);
        const std::string model = ref == study.reference.end() ? "" : ref->second.first;
        const std::string vivo = ref == study.reference.end() ? "" : ref->second.second;
        rows.push_back({r.key, r.quantity, r.unit, r.quantity + " (" + r.unit + ")", model, vivo, r.kneesim});
    }
    rep.table("comparison",
              {{"key", "", "", 3},
               {"quantity", "", "", 3},
               {"unit", "", "", 3},
               {"", "quantity", "", 3},
               {"seed_model", "seed model", "", 3},
               {"seed_in_vivo", "seed in vivo", "", 3},
               {"kneesim", "kneesim", "", 3}},
              std::move(rows));
    std::vector<std::vector<ReportCell>> checks;
    for (const LoadingCheck& c : cmp.checks)
        checks.push_back({c.finding, c.measured, c.passed, std::string(c.passed ? "yes" : "**no**")});
    rep.table("checks",
              {{"finding", "seed finding", "", 3},
               {"measured", "kneesim", "", 3},
               {"passed", "", "", 3},
               {"", "agrees", "", 3}},
              std::move(checks));
    std::string figures;
    std::vector<std::vector<ReportCell>> figureRows;
    for (size_t i = 0; i < study.figures.size(); ++i) {
        figures += (i ? ", " : " ") + study.figures[i].file + " (seed " + study.figures[i].seedFigure + ")";
        figureRows.push_back({study.figures[i].file, study.figures[i].seedFigure});
    }
    rep.jsonRows("figures", {"file", "seed_figure"}, figureRows);
    rep.paragraph(
        "Per condition: `<condition>/` holds the CMC tables, filtered_kinematics.sto, helical_axes.sto and "
        "its summary. Figures:" +
        figures + ".");
    rep.write(dir);
}

std::optional<LoadingComparison> compareAndWriteLoading(const LoadingStudy& study,
                                                        const std::vector<LoadingConditionResult>& results,
                                                        const std::string& dir) {
    const LoadingConditionResult *baseline = nullptr, *contrast = nullptr;
    std::vector<const LoadingConditionResult*> all;
    for (const LoadingConditionResult& r : results) {
        all.push_back(&r);
        if (r.condition == study.baseline) baseline = &r;
        if (r.condition == study.contrast) contrast = &r;
    }
    if (!baseline || !contrast) return std::nullopt;
    LoadingComparison cmp = compareLoading(study, *baseline, *contrast);
    writeLoadingComparison(study, cmp, all, dir);
    return cmp;
}

}  // namespace kneesim
