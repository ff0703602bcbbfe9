// readGaitReportFile: the gait report file (models/studies/gait_report.toml
// documents every key) and the reference EMG timing table it names.
#include "kneesim/GaitReport.h"

#include "StudyFile.h"
#include "kneesim/ModelFile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kneesim {

namespace {

using detail::FieldTable;

int axisIndex(const FieldTable& t, const std::string& key) {
    const std::string a = t.reqString(key);
    if (a == "x") return 0;
    if (a == "y") return 1;
    if (a == "z") return 2;
    t.fail(key, "expected \"x\", \"y\" or \"z\", got '" + a + "'");
    return 0;
}

double unitScale(const FieldTable& t, const std::string& key, bool rotation) {
    const std::string u = t.reqString(key);
    if (rotation && u == "deg") return 180 / M_PI;
    if (rotation && u == "rad") return 1;
    if (!rotation && u == "mm") return 1000;
    if (!rotation && u == "m") return 1;
    t.fail(key, rotation ? "expected \"deg\" or \"rad\" for a rotation" : "expected \"mm\" or \"m\" for a translation");
    return 1;
}

std::vector<GaitEmgReference> readEmgTiming(const std::string& path) {
    detail::StudyFile f(path);
    f.top().allowOnly({"source", "muscles"});
    std::vector<GaitEmgReference> out;
    for (const FieldTable& m : f.top().tableArray("muscles")) {
        m.allowOnly({"emg", "model_muscles", "on_percent", "peak_percent"});
        GaitEmgReference r;
        r.emg = m.reqString("emg");
        r.modelMuscles = detail::reqStringList(m, "model_muscles");
        if (r.modelMuscles.empty()) m.fail("model_muscles", "expected at least one model muscle");
        r.peak_percent = detail::reqInRange(m, "peak_percent", 0, 100);
        const toml::node* n = m.raw().get("on_percent");
        const toml::array* a = n ? n->as_array() : nullptr;
        if (!a) m.fail("on_percent", "expected an array of [start, end] pairs (percent of the cycle)");
        for (const toml::node& e : *a) {
            const toml::array* p = e.as_array();
            if (!p || p->size() != 2 || !(*p)[0].is_number() || !(*p)[1].is_number())
                m.fail("on_percent", "expected [start, end] pairs of numbers");
            const double s = *(*p)[0].value<double>(), en = *(*p)[1].value<double>();
            if (!(s >= 0 && s < en && en <= 100)) m.fail("on_percent", "expected 0 <= start < end <= 100");
            r.on_percent.push_back({s, en});
        }
        out.push_back(r);
    }
    return out;
}

}  // namespace

std::string defaultGaitReportFile() {
    return defaultModelDirectory() + "/studies/gait_report.toml";
}

GaitReportConfig readGaitReportFile(const std::string& path) {
    detail::StudyFile f(path);
    const FieldTable& top = f.top();
    top.allowOnly({"knees", "analysis", "tracking", "verdict", "comparison", "pressure_map"});
    GaitReportConfig c;
    c.source = path;

    const FieldTable knees = top.reqTable("knees");
    for (const auto& [name, node] : knees.raw()) {
        if (!node.is_string()) knees.fail(std::string(name.str()), "expected a model file (a string)");
        c.knees.emplace_back(std::string(name.str()), f.resolve(*node.value<std::string>()));
    }
    if (c.knees.empty()) knees.fail("", "expected at least one knee (name = model file)");

    const FieldTable an = top.reqTable("analysis");
    an.allowOnly({"low_pass_Hz", "filter_order", "rotation_sequence", "sagittal_plane_normal", "muscles",
                  "contact_threshold_N", "tendon_geometry_model", "emg_timing", "emg_threshold_fraction",
                  "emg_min_on_percent", "emg_merge_gap_percent", "emg_threshold_above_minimum", "kinematics",
                  "plateaus", "phases"});
    GaitAnalysisOptions& o = c.analysis;
    o.source = path;
    o.lowPass_Hz = an.reqPositive("low_pass_Hz");
    o.filterOrder = detail::reqInteger(an, "filter_order", 1, 8);
    const std::string seq = an.reqString("rotation_sequence");
    if (seq.size() != 3) an.fail("rotation_sequence", "expected three axes, e.g. \"zxy\" (body-fixed)");
    for (int i = 0; i < 3; ++i) {
        if (seq[i] < 'x' || seq[i] > 'z') an.fail("rotation_sequence", "axes are x, y or z");
        o.rotationSequence[i] = seq[i] - 'x';
    }
    if (o.rotationSequence[0] == o.rotationSequence[1] || o.rotationSequence[1] == o.rotationSequence[2])
        an.fail("rotation_sequence", "consecutive axes must differ");
    o.sagittalPlaneNormal = an.reqVec3("sagittal_plane_normal");
    if (!(o.sagittalPlaneNormal.norm() > 0)) an.fail("sagittal_plane_normal", "expected a non-zero vector");
    o.muscles = detail::reqStringList(an, "muscles");
    o.contactThreshold_N = an.reqNonNegative("contact_threshold_N");
    o.tendonGeometryModel = f.resolve(an.reqString("tendon_geometry_model"));
    o.emg = readEmgTiming(f.resolve(an.reqString("emg_timing")));
    o.onOff.relativeToPeak = true;
    o.onOff.threshold = detail::reqInRange(an, "emg_threshold_fraction", 1e-6, 1);
    const toml::node* above = an.raw().get("emg_threshold_above_minimum");
    if (!above || !above->is_boolean()) an.fail("emg_threshold_above_minimum", "expected true or false");
    o.onOff.aboveMinimum = *above->value<bool>();
    o.onOff.minDuration_percent = detail::reqInRange(an, "emg_min_on_percent", 0, 100);
    o.onOff.mergeGap_percent = detail::reqInRange(an, "emg_merge_gap_percent", 0, 100);
    for (const FieldTable& k : an.tableArray("kinematics")) {
        k.allowOnly({"name", "component", "sign", "unit"});
        GaitKinematicComponent g;
        g.name = k.reqString("name");
        const std::string comp = k.reqString("component");
        const char* names[6] = {"translation_x", "translation_y", "translation_z",
                                "rotation_1",    "rotation_2",    "rotation_3"};
        g.component = -1;
        for (int i = 0; i < 6; ++i)
            if (comp == names[i]) g.component = i;
        if (g.component < 0) k.fail("component", "expected translation_x|y|z or rotation_1|2|3, got '" + comp + "'");
        g.sign = k.reqNumber("sign");
        if (std::abs(g.sign) != 1) k.fail("sign", "expected 1 or -1");
        g.scale = unitScale(k, "unit", g.component >= 3);
        g.unit = k.reqString("unit");
        o.kinematics.push_back(g);
    }
    for (const FieldTable& p : an.tableArray("plateaus")) {
        p.allowOnly({"name", "ap_axis", "ml_axis", "ap_sign", "ml_sign"});
        GaitPlateau g;
        g.name = p.reqString("name");
        g.apAxis = axisIndex(p, "ap_axis");
        g.mlAxis = axisIndex(p, "ml_axis");
        g.apSign = p.reqNumber("ap_sign");
        g.mlSign = p.reqNumber("ml_sign");
        if (std::abs(g.apSign) != 1 || std::abs(g.mlSign) != 1) p.fail("ap_sign", "signs are 1 or -1");
        o.plateaus.push_back(g);
    }

    // The phase windows (required, in order: each phase's FHA runs from its start pose to its end pose).
    for (const FieldTable& p : an.tableArray("phases")) {
        p.allowOnly({"name", "start_percent", "end_percent"});
        PhaseWindow w{p.reqString("name"), detail::reqInRange(p, "start_percent", 0, 100),
                      detail::reqInRange(p, "end_percent", 0, 100)};
        if (!(w.start_percent < w.end_percent)) p.fail("end_percent", "expected end_percent > start_percent");
        o.phases.push_back(w);
    }
    if (o.phases.empty())
        an.fail("phases", "expected at least one [[analysis.phases]] (name, start_percent, end_percent)");

    const FieldTable tr = top.reqTable("tracking");
    tr.allowOnly({"coordinate", "max_mean_abs_error"});
    c.trackedCoordinate = tr.reqString("coordinate");
    c.trackingLimit = tr.reqPositive("max_mean_abs_error");

    const FieldTable v = top.reqTable("verdict");
    v.allowOnly({"within_fraction"});
    c.verdict.withinFraction = detail::reqInRange(v, "within_fraction", 0, 10);

    const std::vector<PhaseWindow>& phases = o.phases;
    for (const FieldTable& m : top.tableArray("pressure_map")) {
        m.allowOnly({"label", "window"});
        GaitPressureMapSpec spec;
        spec.label = m.reqString("label");
        if (spec.label.empty() ||
            spec.label.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") != std::string::npos)
            m.fail("label", "expected a file stem (letters, digits, '_', '-', '.')");
        const std::string w = m.reqString("window");
        const auto it = std::find_if(phases.begin(), phases.end(), [&](const PhaseWindow& p) { return p.name == w; });
        if (it == phases.end()) m.fail("window", "no [[analysis.phases]] named '" + w + "'");
        spec.window = *it;
        c.pressureMaps.push_back(spec);
    }
    for (const FieldTable& r : top.tableArray("comparison")) {
        r.allowOnly({"key", "quantity", "unit", "source", "knee", "against", "series", "statistic", "window",
                     "window_percent", "seed", "seed_direction", "seed_phases"});
        GaitComparisonSpec s;
        s.key = r.reqString("key");
        s.quantity = r.reqString("quantity");
        s.unit = r.reqString("unit");
        s.source = r.reqString("source");
        s.knee = r.reqString("knee");
        s.against = r.optString("against").value_or("");
        for (const std::string& k : {s.knee, s.against})
            if (!k.empty() && std::none_of(c.knees.begin(), c.knees.end(), [&](const auto& e) { return e.first == k; }))
                r.fail(k == s.knee ? "knee" : "against", "'" + k + "' is not one of [knees]");
        s.series = r.reqString("series");
        // The per-phase and stance-path series are named by field; a field the
        // report does not compute would be "n/a" on every run, so it is refused
        // here (GaitReport.cpp's phaseValue and the stance-path fields).
        if (s.series.rfind("phase.", 0) == 0) {
            static const std::vector<std::string> fields{"pt_moment_arm", "intersection_x", "intersection_y",
                                                         "intersection_z"};
            const std::string f = s.series.substr(6);
            if (std::find(fields.begin(), fields.end(), f) == fields.end())
                r.fail("series", "'" + s.series +
                                     "': expected phase.pt_moment_arm or phase.intersection_x/_y/_z, got field '" + f +
                                     "'");
        } else if (s.series.rfind("stance_path.", 0) == 0) {
            static const std::vector<std::string> fields{"ap_excursion", "ml_excursion", "ap_mean", "ml_mean"};
            const std::string rest = s.series.substr(12);
            const size_t dot = rest.find('.');
            const std::string plateau = rest.substr(0, dot), f = dot == std::string::npos ? "" : rest.substr(dot + 1);
            if (std::none_of(o.plateaus.begin(), o.plateaus.end(),
                             [&](const GaitPlateau& g) { return g.name == plateau; }))
                r.fail("series", "'" + s.series + "': '" + plateau + "' is not one of [[analysis.plateaus]]");
            if (std::find(fields.begin(), fields.end(), f) == fields.end())
                r.fail("series", "'" + s.series + "': expected stance_path.<plateau>.ap_excursion, ml_excursion, " +
                                     "ap_mean or ml_mean, got field '" + f + "'");
        }
        s.statistic = r.reqString("statistic");
        if (s.statistic != "max" && s.statistic != "min" && s.statistic != "mean" && s.statistic != "phase_of_max")
            r.fail("statistic", "expected max, min, mean or phase_of_max, got '" + s.statistic + "'");
        // The window: a phase, "stance" (resolved from the cycle), "cycle", or window_percent.
        if (r.has("window_percent")) {
            const auto w = detail::reqNumberList(r, "window_percent", 0, 100);
            if (w.size() != 2 || !(w[0] < w[1])) r.fail("window_percent", "expected [start, end], start < end");
            s.window = {"window_percent", w[0], w[1]};
        } else {
            const std::string w = r.reqString("window");
            s.window = {w, 0, 100};
            const auto it =
                std::find_if(phases.begin(), phases.end(), [&](const PhaseWindow& p) { return p.name == w; });
            if (it != phases.end())
                s.window = *it;
            else if (w != "stance" && w != "cycle")
                r.fail("window", "expected a gait phase, \"stance\" or \"cycle\", got '" + w + "'");
        }
        s.seed = r.optNumber("seed").value_or(std::numeric_limits<double>::quiet_NaN());
        s.seedDirection = int(r.number("seed_direction", 0));
        s.seedPhases = r.optStringList("seed_phases");
        const int given = int(std::isfinite(s.seed)) + int(s.seedDirection != 0) + int(!s.seedPhases.empty());
        if (given != 1) r.fail("seed", "give exactly one of seed, seed_direction (+1/-1), seed_phases");
        if (s.seedDirection != 0 && std::abs(s.seedDirection) != 1) r.fail("seed_direction", "expected 1 or -1");
        // The verdict's band is a fraction of |seed| and its direction seed's
        // sign: a seed of 0 has neither, so every result but exactly 0 would be
        // "off" (GaitReport.cpp, gaitVerdict).
        if (s.seed == 0)
            r.fail("seed",
                   "0 has no direction and no band of within_fraction |seed|: give a non-zero seed "
                   "or seed_direction");
        if ((s.statistic == "phase_of_max") != !s.seedPhases.empty())
            r.fail("seed_phases", "phase_of_max rows, and only they, give seed_phases");
        for (const std::string& p : s.seedPhases)
            if (std::none_of(phases.begin(), phases.end(), [&](const PhaseWindow& w) { return w.name == p; }))
                r.fail("seed_phases", "'" + p + "' is not a gait phase");
        c.comparisons.push_back(s);
    }
    return c;
}

}  // namespace kneesim
