#include "kneesim/LoadingStudy.h"

#include "StudyFile.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"

#include <chrono>
#include <cmath>

namespace kneesim {

std::string defaultLoadingStudyFile() {
    return defaultModelDirectory() + "/studies/loading.toml";
}

const LoadingCondition& LoadingStudy::condition(const std::string& name) const {
    std::string names;
    for (const LoadingCondition& c : conditions) {
        if (c.name == name) return c;
        names += (names.empty() ? "" : ", ") + c.name;
    }
    throw InputError(studyFile, "condition", "no condition '" + name + "' (conditions: " + names + ")");
}

namespace {

void readBand(const detail::FieldTable& t, const std::string& key, double band[2]) {
    const std::vector<double> v = detail::reqNumberList(t, key, 0.0, 120.0);
    if (v.size() != 2 || !(v[0] < v[1])) t.fail(key, "expected [low, high] flexion (deg) with low < high");
    band[0] = v[0];
    band[1] = v[1];
}

}  // namespace

LoadingStudy loadLoadingStudy(const std::string& path) {
    const detail::StudyFile file(path);
    const detail::FieldTable& top = file.top();
    top.allowOnly({"flexion_study", "loads", "duration_s", "condition", "comparison", "analysis", "sensitivity",
                   "reference", "findings", "figure"});
    LoadingStudy st;
    st.studyFile = path;
    st.flexion = loadKneeFlexionStudy(file.resolve(top.reqString("flexion_study")));
    st.flexion.duration_s = detail::reqInRange(top, "duration_s", 0.01, 600.0);
    st.loadsFile = file.resolve(top.reqString("loads"));
    st.loads = readStudyLoads(st.loadsFile);

    const std::vector<detail::FieldTable> conditions = top.tableArray("condition");
    if (conditions.empty()) top.fail("condition", "expected at least one [[condition]] block");
    for (const detail::FieldTable& c : conditions) {
        c.allowOnly({"name", "linear_forces", "torsion_springs", "quadriceps_event", "quadriceps_side"});
        LoadingCondition lc;
        lc.name = c.reqString("name");
        if (lc.name.empty() || lc.name.find_first_of("/\\ .") != std::string::npos)
            c.fail("name", "expected a non-empty name without '/', '\\', '.' or spaces (it names a folder)");
        for (const LoadingCondition& other : st.conditions)
            if (other.name == lc.name) c.fail("name", "condition '" + lc.name + "' is defined twice");
        lc.linearForces = detail::reqStringList(c, "linear_forces");
        lc.torsionSprings = detail::reqStringList(c, "torsion_springs");
        for (const std::string& n : lc.linearForces)
            if (!st.loads.findLinearForce(n)) c.fail("linear_forces", "no [linear_force." + n + "] in " + st.loadsFile);
        for (const std::string& n : lc.torsionSprings)
            if (!st.loads.findTorsionSpring(n))
                c.fail("torsion_springs", "no [torsion_spring." + n + "] in " + st.loadsFile);
        lc.quadricepsEvent = c.reqString("quadriceps_event");
        if (lc.quadricepsEvent != "extension" && lc.quadricepsEvent != "flexion")
            c.fail("quadriceps_event", "expected extension or flexion, got '" + lc.quadricepsEvent + "'");
        const std::string side = c.reqString("quadriceps_side");
        if (side != "before" && side != "after") c.fail("quadriceps_side", "expected before or after");
        lc.expectedQuadricepsSide = side == "before" ? -1 : 1;
        st.conditions.push_back(lc);
    }

    const detail::FieldTable cmp = top.reqTable("comparison");
    cmp.allowOnly({"baseline", "contrast"});
    st.baseline = cmp.reqString("baseline");
    st.contrast = cmp.reqString("contrast");
    for (const char* key : {"baseline", "contrast"}) {
        const std::string& n = std::string(key) == "baseline" ? st.baseline : st.contrast;
        bool found = false;
        for (const LoadingCondition& c : st.conditions) found = found || c.name == n;
        if (!found) cmp.fail(key, "no [[condition]] named '" + n + "'");
    }

    const detail::FieldTable a = top.reqTable("analysis");
    a.allowOnly({"low_pass_Hz", "filter_order", "helical_step_deg", "from_s", "flexion_coordinate",
                 "anterior_coordinate", "internal_rotation_coordinate", "superior_patella_coordinate", "quadriceps",
                 "extended_deg", "flexed_deg"});
    LoadingAnalysisOptions& o = st.analysis;
    o.lowPass_Hz = a.reqPositive("low_pass_Hz");
    o.filterOrder = detail::reqInteger(a, "filter_order", 1, 8);
    o.helicalStep_deg = detail::reqInRange(a, "helical_step_deg", 0.5, 45.0);
    o.from_s = a.reqNonNegative("from_s");
    if (!(o.from_s < st.flexion.duration_s)) a.fail("from_s", "must be below duration_s");
    o.flexionCoordinate = a.reqString("flexion_coordinate");
    o.anteriorCoordinate = a.reqString("anterior_coordinate");
    o.internalRotationCoordinate = a.reqString("internal_rotation_coordinate");
    o.superiorPatellaCoordinate = a.reqString("superior_patella_coordinate");
    o.quadriceps = detail::reqStringList(a, "quadriceps");
    if (o.quadriceps.empty()) a.fail("quadriceps", "expected at least one muscle");
    readBand(a, "extended_deg", o.extendedBand_deg);
    readBand(a, "flexed_deg", o.flexedBand_deg);

    const detail::FieldTable sens = top.reqTable("sensitivity");
    sens.allowOnly({"bundles", "reference_strain_increase", "stiffness_factor"});
    st.sensitivity.bundles = detail::reqStringList(sens, "bundles");
    st.sensitivity.referenceStrainIncrease = sens.reqNumber("reference_strain_increase");
    st.sensitivity.stiffnessFactor = sens.reqPositive("stiffness_factor");

    const detail::FieldTable fd = top.reqTable("findings");
    fd.allowOnly({"anterior_tibia_flexed_mm", "superior_patella_flexed_above_mm", "pt_moment_arm_smaller_fraction",
                  "quadriceps_lead_max_cycles"});
    LoadingFindings& f = st.findings;
    const std::vector<double> ant = detail::reqNumberList(fd, "anterior_tibia_flexed_mm", -1000.0, 1000.0);
    if (ant.size() != 2 || !(ant[0] < ant[1]))
        fd.fail("anterior_tibia_flexed_mm", "expected [low, high] (mm) with low < high");
    f.anteriorTibiaFlexed_mm[0] = ant[0];
    f.anteriorTibiaFlexed_mm[1] = ant[1];
    f.superiorPatellaFlexedAbove_mm = detail::reqInRange(fd, "superior_patella_flexed_above_mm", -1000.0, 1000.0);
    f.ptMomentArmSmallerFraction = detail::reqInRange(fd, "pt_moment_arm_smaller_fraction", 0.0, 1.0);
    f.quadricepsLeadMax_cycles = detail::reqInRange(fd, "quadriceps_lead_max_cycles", 0.0, 1.0);
    if (!(f.quadricepsLeadMax_cycles > 0)) fd.fail("quadriceps_lead_max_cycles", "expected a number in (0, 1]");

    const std::vector<detail::FieldTable> figures = top.tableArray("figure");
    if (figures.empty()) top.fail("figure", "expected at least one [[figure]] block (file, seed_figure)");
    for (const detail::FieldTable& g : figures) {
        g.allowOnly({"file", "seed_figure"});
        st.figures.push_back({g.reqString("file"), g.reqString("seed_figure")});
        if (st.figures.back().file.empty()) g.fail("file", "expected a file name");
    }

    for (const detail::FieldTable& r : top.tableArray("reference")) {
        r.allowOnly({"key", "seed_model", "in_vivo"});
        st.reference[r.reqString("key")] = {r.reqString("seed_model"), r.reqString("in_vivo")};
    }
    return st;
}

LoadingConditionResult runLoadingCondition(
    const LoadingStudy& study, const std::string& name, const ModelChanges& changes, StopToken stop,
    const std::function<void(const SimTK::State&, const MuscleCmcWindow&, double)>& progress,
    const FrameObserver& frame) {
    const LoadingCondition& c = study.condition(name);
    KneeFlexionStudy fs = study.flexion;
    fs.studyFile = study.studyFile;
    for (const std::string& n : c.linearForces) fs.linearLoads.push_back(*study.loads.findLinearForce(n));
    for (const std::string& n : c.torsionSprings) fs.torsionSprings.push_back(*study.loads.findTorsionSpring(n));
    fs.modelChanges.removedBundles.insert(fs.modelChanges.removedBundles.end(), changes.removedBundles.begin(),
                                          changes.removedBundles.end());
    fs.modelChanges.overrides.insert(fs.modelChanges.overrides.end(), changes.overrides.begin(),
                                     changes.overrides.end());

    LoadingConditionResult r;
    r.condition = name;
    r.modelChanges = fs.modelChanges;
    std::vector<LoadingSample> samples;
    int windows = 0;
    r.run = runKneeFlexionStudy(fs, stop,
                                {1,
                                 [&](const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                                     samples.push_back(sampleLoadingState(s));
                                     if (progress && ++windows % 10 == 0) progress(s, w, wall);
                                 },
                                 frame});
    const MuscleCmcStats& cs = r.run.cmc->stats();
    r.cpuInWindows_s =
        cs.desiredAccelerations_s + cs.linearize_s + cs.bounds_s + cs.optimize_s + cs.excitations_s + cs.integrate_s;
    if (samples.size() < 2 || samples.back().time_s < study.analysis.from_s) {
        r.analysisWarnings.push_back(
            "condition " + name + ": the run ended at t = " + std::to_string(r.run.simulated_s) +
            " s, before the analysed span (from " + std::to_string(study.analysis.from_s) + " s): no analysis");
        return r;
    }
    SimTK::State templ = r.run.model->system().getDefaultState();
    r.analysis = analyseLoading(*r.run.model, templ, samples, study.analysis, c.quadricepsEvent, study.studyFile);
    return r;
}

}  // namespace kneesim
