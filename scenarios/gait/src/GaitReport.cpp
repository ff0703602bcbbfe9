#include "kneesim/GaitReport.h"

#include "ReportFormat.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/PressureMaps.h"
#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <sstream>

namespace kneesim {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using detail::fmt;
using detail::num;

const GaitKneeAnalysis* findKnee(const std::vector<GaitKneeAnalysis>& knees, const std::string& name) {
    for (const GaitKneeAnalysis& k : knees)
        if (k.knee == name) return &k;
    return nullptr;
}

PhaseWindow resolveWindow(const PhaseWindow& w, double toeOff_percent) {
    if (w.name == "stance") return {"stance", 0, toeOff_percent};
    return w;
}

double pick(const PhaseStatistics& s, const std::string& statistic) {
    return statistic == "max" ? s.max : statistic == "min" ? s.min : s.mean;
}

// A per-phase value (mm) of one knee; NaN when undefined.
double phaseValue(const GaitPhaseAxis& p, const std::string& field) {
    if (field == "pt_moment_arm") return 1000 * p.ptMomentArm_m;
    const int axis = field == "intersection_x" ? 0 : field == "intersection_y" ? 1 : field == "intersection_z" ? 2 : -1;
    if (axis >= 0) return p.hasIntersection ? 1000 * p.intersection_m[axis] : kNaN;
    return kNaN;
}

bool phaseInside(const PhaseWindow& phase, const PhaseWindow& window) {
    return phase.start_percent >= window.start_percent - 1e-9 && phase.end_percent <= window.end_percent + 1e-9;
}

// One knee's statistic of a time series over the window (includes the window's end).
const std::vector<double>& seriesOf(const GaitKneeAnalysis& k, const GaitComparisonSpec& s, const std::string& file) {
    const std::vector<double>* v = k.find(s.series);
    if (!v) {
        std::string have;
        for (const std::string& n : k.seriesOrder) have += (have.empty() ? "" : ", ") + n;
        throw InputError(file, "comparison '" + s.key + "', series",
                         "'" + s.series + "' is not a series of knee " + k.knee + " (has: " + have + ")");
    }
    return *v;
}

double seriesStatistic(const GaitKneeAnalysis& k, const GaitComparisonSpec& s, const PhaseWindow& w,
                       const std::string& file) {
    const std::vector<double>* v = &seriesOf(k, s, file);
    return pick(windowStatistics(k.percent, *v, w, true), s.statistic);
}

// The phase holding the series' maximum over the window; "" when none.
std::string phaseOfMax(const GaitKneeAnalysis& k, const GaitComparisonSpec& s, const PhaseWindow& w,
                       const std::string& file) {
    const std::vector<double>* v = &seriesOf(k, s, file);
    const PhaseStatistics st = windowStatistics(k.percent, *v, w, true);
    if (st.samples == 0) return "";
    std::vector<PhaseWindow> windows;
    for (const GaitPhaseAxis& p : k.phases) windows.push_back(p.window);
    const int i = phaseIndexAt(windows, st.maxAt_percent);
    return i < 0 ? "" : windows[size_t(i)].name;
}

}  // namespace

std::string gaitVerdict(const GaitComparisonSpec& row, double k, const GaitVerdictRule& rule) {
    if (!std::isfinite(k)) return "n/a";
    if (std::isfinite(row.seed)) {
        if (std::abs(k - row.seed) <= rule.withinFraction * std::abs(row.seed))
            return "within " + fmt(100 * rule.withinFraction, 0) + " %";
        return k * row.seed > 0 ? "same direction" : "off";
    }
    return k * row.seedDirection > 0 ? "same direction" : "off";
}

std::vector<GaitComparisonRow> compareGaitKnees(const GaitReportConfig& config,
                                                const std::vector<GaitKneeAnalysis>& knees) {
    std::vector<GaitComparisonRow> rows;
    for (const GaitComparisonSpec& s : config.comparisons) {
        GaitComparisonRow r;
        r.spec = s;
        r.kneesim = kNaN;
        const GaitKneeAnalysis* a = findKnee(knees, s.knee);
        const GaitKneeAnalysis* b = s.against.empty() ? nullptr : findKnee(knees, s.against);
        if (!a || (!s.against.empty() && !b)) {
            r.kneesimText = "not run";
            r.verdict = "not run";
            rows.push_back(r);
            continue;
        }
        const PhaseWindow window = resolveWindow(s.window, a->toeOff_percent);
        // A record that ends inside the row's window (a knee whose CMC failed)
        // gives a number over what it covers, never a verdict: the seed's value
        // is over the whole window. 1 % of slack: the last window's end.
        double coveredTo_percent = a->percent.empty() ? 0 : a->percent.back();
        if (b) coveredTo_percent = std::min(coveredTo_percent, b->percent.empty() ? 0 : b->percent.back());
        const double needed_percent = s.series.rfind("stance_path.", 0) == 0 ? a->toeOff_percent : window.end_percent;
        const bool covered = coveredTo_percent >= needed_percent - 1.0;
        const std::string uncovered = "record ends at " + fmt(coveredTo_percent, 0) + " % of the cycle";
        if (s.statistic == "phase_of_max") {
            const std::string phase = phaseOfMax(*a, s, window, config.source);
            r.kneesimText = phase.empty() ? "n/a" : phase;
            r.verdict = !covered        ? uncovered
                        : phase.empty() ? "n/a"
                        : std::find(s.seedPhases.begin(), s.seedPhases.end(), phase) != s.seedPhases.end()
                            ? "same phase"
                            : "off";
            rows.push_back(r);
            continue;
        }
        if (s.series.rfind("phase.", 0) == 0) {
            // Phase-wise first (knee - against per phase), then the statistic over the phases in the window.
            const std::string field = s.series.substr(6);
            std::vector<double> values;
            for (size_t i = 0; i < a->phases.size(); ++i) {
                if (!phaseInside(a->phases[i].window, window)) continue;
                double v = phaseValue(a->phases[i], field);
                if (b) v = i < b->phases.size() ? v - phaseValue(b->phases[i], field) : kNaN;
                if (std::isfinite(v)) values.push_back(v);
            }
            if (!values.empty()) {
                double sum = 0;
                for (double v : values) sum += v;
                r.kneesim = s.statistic == "max"   ? *std::max_element(values.begin(), values.end())
                            : s.statistic == "min" ? *std::min_element(values.begin(), values.end())
                                                   : sum / double(values.size());
            }
        } else if (s.series.rfind("stance_path.", 0) == 0) {
            const std::string rest = s.series.substr(12);
            const size_t dot = rest.find('.');
            const std::string plateau = rest.substr(0, dot),
                              field = dot == std::string::npos ? "" : rest.substr(dot + 1);
            auto value = [&](const GaitKneeAnalysis& k) {
                const auto it = k.stancePaths.find(plateau);
                if (it == k.stancePaths.end() || it->second.samples == 0) return kNaN;
                const CentreOfPressurePath& p = it->second;
                return 1000 * (field == "ap_excursion"   ? p.apExcursion_m
                               : field == "ml_excursion" ? p.mlExcursion_m
                               : field == "ap_mean"      ? p.apMean_m
                               : field == "ml_mean"      ? p.mlMean_m
                                                         : kNaN);
            };
            r.kneesim = b ? value(*a) - value(*b) : value(*a);
        } else {
            r.kneesim = seriesStatistic(*a, s, window, config.source);
            if (b) r.kneesim -= seriesStatistic(*b, s, window, config.source);
        }
        r.kneesimText = fmt(r.kneesim);
        r.verdict = covered ? gaitVerdict(s, r.kneesim, config.verdict) : uncovered;
        rows.push_back(r);
    }
    return rows;
}

namespace {

void writeSeries(const GaitKneeAnalysis& a, const std::string& path) {
    std::vector<std::string> labels{"percent_of_cycle"};
    for (const std::string& n : a.seriesOrder) labels.push_back(n);
    StoTable t("gait_series", labels, /*inDegrees=*/true);
    for (size_t i = 0; i < a.time_s.size(); ++i) {
        std::vector<double> row{a.percent[i]};
        for (const std::string& n : a.seriesOrder) row.push_back(a.series.at(n)[i]);
        t.appendRow(a.time_s[i], row);
    }
    t.write(path);
}

void writePhases(const GaitKneeAnalysis& a, const GaitCycleInfo& c, const std::string& path) {
    // Time column: the phase's middle. Positions in mm, angles in deg.
    StoTable t("gait_phases",
               {"start_percent", "end_percent", "defined", "n_x", "n_y", "n_z", "point_x_mm", "point_y_mm",
                "point_z_mm", "rotation", "translation_mm", "sagittal_intersection", "intersection_x_mm",
                "intersection_y_mm", "intersection_z_mm", "pt_moment_arm_mm"},
               /*inDegrees=*/true);
    const double period = c.nextHeelStrike_s - c.heelStrike_s;
    for (const GaitPhaseAxis& p : a.phases) {
        const FiniteHelicalAxis& x = p.axis;
        const double mid = c.heelStrike_s + 0.5 * (p.window.start_percent + p.window.end_percent) / 100 * period;
        t.appendRow(mid, {p.window.start_percent, p.window.end_percent, x.defined ? 1.0 : 0.0, x.direction[0],
                          x.direction[1], x.direction[2], 1000 * x.point_m[0], 1000 * x.point_m[1], 1000 * x.point_m[2],
                          x.angle_rad * 180 / M_PI, 1000 * x.translation_m, p.hasIntersection ? 1.0 : 0.0,
                          p.hasIntersection ? 1000 * p.intersection_m[0] : kNaN,
                          p.hasIntersection ? 1000 * p.intersection_m[1] : kNaN,
                          p.hasIntersection ? 1000 * p.intersection_m[2] : kNaN, 1000 * p.ptMomentArm_m});
    }
    t.write(path);
}

// One knee's pressure maps: per [[pressure_map]], the states.sto row of peak
// total contact force within its phase of the cycle. Empty for a knee without
// contact (the kinematic knee) or without maps asked for.
std::vector<PressureMapRecord> writeKneePressureMaps(const GaitReportConfig& config, const GaitKneeAnalysis& k,
                                                     const GaitCycleInfo& c, const fs::path& folder) {
    if (config.pressureMaps.empty()) return {};
    KneeModel model(loadChangedModel(k.modelFile, nullptr, k.modelChanges, k.folder + ": model_changes"));
    if (!model.contact()) return {};
    const std::string statesPath = (folder / "states.sto").string();
    const StoTable states = readStoFile(statesPath);
    StatesReplay replay(model, states, statesPath);
    const double period = c.nextHeelStrike_s - c.heelStrike_s;
    std::vector<PressureMapInstant> instants;
    for (const GaitPressureMapSpec& m : config.pressureMaps) {
        const double from = c.heelStrike_s + m.window.start_percent / 100 * period;
        const double to = c.heelStrike_s + m.window.end_percent / 100 * period;
        for (PressureMapInstant& p : contactForcePeaks(replay, from, to))
            if (p.label == "peak_total") {
                p.label = m.label;
                p.reason = m.window.name + " (" + fmt(m.window.start_percent, 0) + "-" + fmt(m.window.end_percent, 0) +
                           " %): " + p.reason;
                instants.push_back(p);
            }
    }
    return writePressureMaps(replay, instants, (folder / "pressure_maps").string());
}

nlohmann::json intervalsJson(const std::vector<PercentInterval>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const PercentInterval& i : v) a.push_back({i.start_percent, i.end_percent});
    return a;
}

}  // namespace

GaitReportResult writeGaitReport(const GaitReportInputs& in) {
    const GaitReportConfig config = readGaitReportFile(in.reportFile);
    GaitReportResult result;
    const fs::path out(in.outDir);
    result.cycle = readGaitCycleJson((out / "gait_cycle.json").string());
    const GaitCycleInfo& cycle = result.cycle;
    const auto knees = in.knees.empty() ? config.knees : in.knees;
    std::exception_ptr firstError;
    for (const auto& [name, model] : knees) {
        if (!fs::is_directory(out / name)) {
            result.missingKnees.push_back(name);
            continue;
        }
        // One knee's unreadable record (e.g. a CMC that failed in its first
        // window) leaves it out of the comparison, not the others; with no
        // knee analysable the first error is the answer (bad input).
        try {
            result.knees.push_back(analyseGaitKnee(name, model, (out / name).string(), cycle, config.analysis));
        } catch (const std::exception& e) {
            if (!firstError) firstError = std::current_exception();
            result.missingKnees.push_back(name);
            result.notAnalysed.push_back(name + ": " + e.what());
        }
    }
    if (result.knees.empty() && firstError) std::rethrow_exception(firstError);
    result.rows = compareGaitKnees(config, result.knees);
    std::vector<std::pair<std::string, std::vector<PressureMapRecord>>> maps;
    std::vector<std::string> mapWarnings;
    for (const GaitKneeAnalysis& k : result.knees) {
        writeSeries(k, (out / k.knee / "gait_series.sto").string());
        writePhases(k, cycle, (out / k.knee / "gait_phases.sto").string());
        // A knee whose maps cannot be made keeps its comparison rows.
        try {
            std::vector<PressureMapRecord> m = writeKneePressureMaps(config, k, cycle, out / k.knee);
            if (!m.empty()) maps.emplace_back(k.knee, std::move(m));
        } catch (const std::exception& e) {
            mapWarnings.push_back(k.knee + ": no pressure maps: " + e.what());
        }
    }

    nlohmann::json js;
    js["report_file"] = in.reportFile;
    js["cycle"] = {{"foot", cycle.foot},
                   {"heel_strike_s", cycle.heelStrike_s},
                   {"toe_off_s", cycle.toeOff_s},
                   {"next_heel_strike_s", cycle.nextHeelStrike_s},
                   {"toe_off_percent", cycle.toeOff_percent()},
                   {"threshold_N", cycle.threshold_N},
                   {"body_weight_N", cycle.bodyWeight_N}};
    js["knees"] = nlohmann::json::array();
    for (const GaitKneeAnalysis& k : result.knees) js["knees"].push_back(k.knee);
    // Each series' unit (gait_series.sto's columns), so that readers (plot_gait.py)
    // label axes from the analysis, not from the names.
    js["series_units"] = nlohmann::json::object();
    for (const GaitKneeAnalysis& k : result.knees)
        for (const std::string& n : k.seriesOrder) {
            const auto u = k.units.find(n);
            js["series_units"][n] = u == k.units.end() ? "" : u->second;
        }
    js["missing_knees"] = result.missingKnees;
    js["not_analysed"] = result.notAnalysed;
    js["verdict_rule"] = {{"within_fraction", config.verdict.withinFraction}};

    std::ostringstream md;
    md << "# Gait comparison (seed Chapter 5)\n\nCycle of `" << cycle.foot << "`: heel strike "
       << fmt(cycle.heelStrike_s, 4) << " s, toe-off " << fmt(cycle.toeOff_s, 4) << " s ("
       << fmt(cycle.toeOff_percent(), 1) << " % of the cycle), next heel strike " << fmt(cycle.nextHeelStrike_s, 4)
       << " s; vertical-GRF threshold " << fmt(cycle.threshold_N, 1) << " N. Body weight " << fmt(cycle.bodyWeight_N, 1)
       << " N (contact forces in BW are divided by it).  \nReport file: `" << in.reportFile << "`  \nKnees analysed: ";
    for (const GaitKneeAnalysis& k : result.knees) md << "`" << k.knee << "` ";
    if (!result.missingKnees.empty()) {
        md << "; not run: ";
        for (const std::string& k : result.missingKnees) md << "`" << k << "` ";
    }
    for (const std::string& why : result.notAnalysed) md << "  \nNot analysed: " << why;
    md << "\n\nVerdict: *within " << fmt(100 * config.verdict.withinFraction, 0)
       << " %* when |kneesim - seed| <= " << fmt(config.verdict.withinFraction)
       << " |seed|; else *same direction* when "
       << "both have one sign; else *off*; *record ends at X %* when a knee's record (a failed CMC) does not cover "
          "the row's window. Kinematics low-passed at "
       << fmt(config.analysis.lowPass_Hz, 1) << " Hz (order " << config.analysis.filterOrder
       << " per pass, zero lag) before the FHA.\n\n";

    md << "| quantity | seed | kneesim | verdict |\n|---|---|---|---|\n";
    js["comparison"] = nlohmann::json::array();
    for (const GaitComparisonRow& r : result.rows) {
        const GaitComparisonSpec& s = r.spec;
        std::string seed;
        if (std::isfinite(s.seed))
            seed = fmt(s.seed, 1);
        else if (s.seedDirection != 0)
            seed = s.seedDirection > 0 ? "> 0" : "< 0";
        else
            for (const std::string& p : s.seedPhases) seed += (seed.empty() ? "" : " / ") + p;
        md << "| " << s.quantity << (s.unit.empty() ? "" : " (" + s.unit + ")") << " | " << seed << " | "
           << r.kneesimText << " | " << r.verdict << " |\n";
        js["comparison"].push_back({{"key", s.key},
                                    {"quantity", s.quantity},
                                    {"unit", s.unit},
                                    {"source", s.source},
                                    {"seed", num(s.seed)},
                                    {"seed_direction", s.seedDirection},
                                    {"seed_phases", s.seedPhases},
                                    {"kneesim", num(r.kneesim)},
                                    {"kneesim_text", r.kneesimText},
                                    {"verdict", r.verdict}});
    }

    md << "\n## Tracking and reserves over the cycle\n\n| knee | coordinate | mean abs error | max abs error | "
          "reserve RMS | reserve peak | within limit |\n|---|---|---|---|---|---|---|\n";
    js["tracking"] = nlohmann::json::object();
    for (const GaitKneeAnalysis& k : result.knees) {
        nlohmann::json arr = nlohmann::json::array();
        for (const GaitCoordinateTracking& t : k.tracking) {
            const bool limited = t.coordinate == config.trackedCoordinate;
            const bool within = t.meanAbsError <= config.trackingLimit;
            md << "| " << k.knee << " | " << t.coordinate << " | " << fmt(t.meanAbsError) << " | " << fmt(t.maxAbsError)
               << " | " << fmt(t.rmsReserve) << " | " << fmt(t.peakReserve) << " | "
               << (limited ? (within ? "yes" : "**no**") : "") << " |\n";
            arr.push_back({{"coordinate", t.coordinate},
                           {"mean_abs_error", num(t.meanAbsError)},
                           {"max_abs_error", num(t.maxAbsError)},
                           {"reserve_rms", num(t.rmsReserve)},
                           {"reserve_peak", num(t.peakReserve)},
                           {"limit", limited ? num(config.trackingLimit) : nlohmann::json(nullptr)},
                           {"within_limit", limited ? nlohmann::json(within) : nlohmann::json(nullptr)}});
        }
        js["tracking"][k.knee] = arr;
    }
    md << "\nLimit: mean |error| of `" << config.trackedCoordinate << "` <= " << fmt(config.trackingLimit, 1)
       << " (tracking.sto units: deg for rotations). Reserves in N m (rotations) or N.\n";

    md << "\n## Excitation on/off against the reference EMG timing\n\nOn: mean excitation of the model muscles >= "
       << fmt(100 * config.analysis.onOff.threshold, 0)
       << (config.analysis.onOff.aboveMinimum ? " % of its range above its minimum" : " % of its peak")
       << " over the cycle, bursts shorter than " << fmt(config.analysis.onOff.minDuration_percent, 1)
       << " % dropped, gaps shorter than " << fmt(config.analysis.onOff.mergeGap_percent, 1)
       << " % bridged. Overlap = |sim n ref| / |sim u ref|; agreement = fraction of the cycle where both are on or "
          "both off.\n\n| knee | muscle | reference on (%) | simulated on (%) | overlap | agreement |\n"
          "|---|---|---|---|---|---|\n";
    js["emg"] = nlohmann::json::object();
    for (const GaitKneeAnalysis& k : result.knees) {
        nlohmann::json arr = nlohmann::json::array();
        for (const GaitEmgComparison& e : k.emg) {
            auto text = [](const std::vector<PercentInterval>& v) {
                std::string s;
                for (const PercentInterval& i : v)
                    s += (s.empty() ? "" : ", ") + fmt(i.start_percent, 0) + "-" + fmt(i.end_percent, 0);
                return s.empty() ? std::string("none") : s;
            };
            md << "| " << k.knee << " | " << e.reference.emg << " | " << text(e.reference.on_percent) << " | "
               << text(e.simulated) << " | " << fmt(e.agreement.overlap_fraction) << " | "
               << fmt(e.agreement.agreement_fraction) << " |\n";
            arr.push_back({{"emg", e.reference.emg},
                           {"series", e.series},
                           {"model_muscles", e.reference.modelMuscles},
                           {"reference_on_percent", intervalsJson(e.reference.on_percent)},
                           {"reference_peak_percent", e.reference.peak_percent},
                           {"simulated_on_percent", intervalsJson(e.simulated)},
                           {"overlap_fraction", num(e.agreement.overlap_fraction)},
                           {"agreement_fraction", num(e.agreement.agreement_fraction)},
                           {"onset_difference_percent", e.agreement.onsetDifference_percent},
                           {"offset_difference_percent", e.agreement.offsetDifference_percent}});
        }
        js["emg"][k.knee] = arr;
    }

    md << "\n## Contact-centre paths in stance (tibia frame, mm)\n\n| knee | plateau | AP excursion | ML excursion | "
          "AP mean | ML mean | samples |\n|---|---|---|---|---|---|---|\n";
    js["stance_paths"] = nlohmann::json::object();
    js["warnings"] = nlohmann::json::object();
    for (const GaitKneeAnalysis& k : result.knees) {
        nlohmann::json obj = nlohmann::json::object();
        for (const auto& [plateau, p] : k.stancePaths) {
            md << "| " << k.knee << " | " << plateau << " | " << fmt(1000 * p.apExcursion_m, 1) << " | "
               << fmt(1000 * p.mlExcursion_m, 1) << " | " << fmt(1000 * p.apMean_m, 1) << " | "
               << fmt(1000 * p.mlMean_m, 1) << " | " << p.samples << " |\n";
            obj[plateau] = {{"ap_excursion_mm", 1000 * p.apExcursion_m},
                            {"ml_excursion_mm", 1000 * p.mlExcursion_m},
                            {"ap_mean_mm", 1000 * p.apMean_m},
                            {"ml_mean_mm", 1000 * p.mlMean_m},
                            {"samples", p.samples}};
        }
        js["stance_paths"][k.knee] = obj;
        js["warnings"][k.knee] = k.warnings;
        for (const std::string& w : k.warnings) md << "\nWarning (" << k.knee << "): " << w << "\n";
    }
    js["pressure_maps"] = nlohmann::json::object();
    if (!maps.empty())
        md << "\n## Contact pressure maps\n\nPer knee with a cartilage contact, at the peak total contact force "
              "within each window (tables: per triangle; figures: tools/plot_pressure_map.py).\n";
    for (const auto& [knee, records] : maps) {
        md << pressureMapsMarkdown(records, knee + "/pressure_maps", "`" + knee + "`", 3);
        nlohmann::json arr = nlohmann::json::array();
        for (const PressureMapRecord& m : records)
            arr.push_back({{"label", m.instant.label},
                           {"reason", m.instant.reason},
                           {"time_s", m.instant.time_s},
                           {"total_force_N", m.totalForce_N},
                           {"total_area_m2", m.totalArea_m2},
                           {"peak_pressure_Pa", m.peakPressure_Pa},
                           {"file", knee + "/pressure_maps/" + m.csvFile}});
        js["pressure_maps"][knee] = arr;
    }
    js["pressure_map_warnings"] = mapWarnings;
    for (const std::string& w : mapWarnings) md << "\nWarning: " << w << "\n";
    md << "\nPer knee: `<knee>/gait_series.sto` (series over the cycle, percent column first) and "
          "`<knee>/gait_phases.sto` (FHA, sagittal intersection and PT moment arm per phase). Figures (when plotted): "
          "excitations_vs_emg.png (Figure 43), secondary_kinematics.png (44), fha_direction.png (45), "
          "fha_intersection_pt_moment_arm.png (46), ligament_forces.png (47), muscle_forces.png (48), "
          "contact_paths.png (49), contact_forces_bw.png (50).\n";
    writeTextFileAtomically((out / "summary.md").string(), md.str());
    writeTextFileAtomically((out / "summary.json").string(), js.dump(2) + "\n");
    return result;
}

}  // namespace kneesim
