#include "kneesim/LaxityStudy.h"

#include "RangeCheck.h"
#include "StudyFile.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/QuasiStaticPassiveFlexion.h"

#include <chrono>
#include <cmath>
#include <filesystem>

namespace kneesim {

std::string defaultLaxityStudyFile() {
    return defaultModelDirectory() + "/studies/laxity.toml";
}

LaxityStudy loadLaxityStudy(const std::string& path) {
    const detail::StudyFile file(path);
    const detail::FieldTable& top = file.top();
    top.allowOnly({"model", "literature", "conditions", "tests", "loads", "passive", "equilibrium"});
    LaxityStudy st;
    st.studyFile = path;
    st.modelFile = file.resolve(top.reqString("model"));
    st.literatureFile = file.resolve(top.reqString("literature"));

    const detail::FieldTable c = top.reqTable("conditions");
    c.allowOnly({"removed_bundles"});
    st.conditions.removedBundles = detail::reqStringList(c, "removed_bundles");

    const detail::FieldTable t = top.reqTable("tests");
    t.allowOnly({"run", "ap_angles_deg", "ie_angles_deg", "vv_angles_deg"});
    for (const std::string& name : detail::reqStringList(t, "run"))
        st.tests.push_back(parseLaxityTest(name, path + ": " + t.where("run")));
    for (LaxityTest test : {LaxityTest::AnteriorPosterior, LaxityTest::InternalExternal, LaxityTest::VarusValgus}) {
        const std::string key = std::string(laxityTestName(test)) + "_angles_deg";
        st.angles_deg[test] = detail::reqNumberList(t, key, 0.0, 120.0);
    }

    LaxityOptions& o = st.options;
    const detail::FieldTable l = top.reqTable("loads");
    l.allowOnly({"steps", "ap_peak_force_N", "ie_peak_torque_Nm", "vv_peak_torque_Nm", "ap_application_point_m",
                 "ap_application_offset_ml_m"});
    o.loadSteps = detail::reqInteger(l, "steps", 1, 200);
    o.apPeakForce_N = l.reqPositive("ap_peak_force_N");
    o.iePeakTorque_Nm = l.reqPositive("ie_peak_torque_Nm");
    o.vvPeakTorque_Nm = l.reqPositive("vv_peak_torque_Nm");
    o.apApplicationPoint_T = l.reqVec3("ap_application_point_m");
    o.apApplicationOffsetML_m = l.reqNumber("ap_application_offset_ml_m");

    const detail::FieldTable p = top.reqTable("passive");
    p.allowOnly({"path", "step_deg", "max_flexion_deg", "half_cycle_s", "report_interval_s", "integrator_accuracy",
                 "tracked_attachment_bundles"});
    const std::string pathName = p.reqString("path");
    if (pathName == "quasi_static")
        o.passivePath = LaxityOptions::PassivePath::QuasiStatic;
    else if (pathName == "dynamic")
        o.passivePath = LaxityOptions::PassivePath::Dynamic;
    else
        p.fail("path", "expected \"quasi_static\" or \"dynamic\", got \"" + pathName + "\"");
    o.passiveStep_deg = detail::reqInRange(p, "step_deg", 0.01, 10.0);
    o.passiveMaxFlexion_deg = detail::reqInRange(p, "max_flexion_deg", 1.0, 120.0);
    o.passiveHalfCycle_s = p.reqPositive("half_cycle_s");
    o.passiveReportInterval_s = p.reqPositive("report_interval_s");
    o.integratorAccuracy = detail::reqInRange(p, "integrator_accuracy", 1e-12, 1e-1);
    o.passiveTrackedBundles = detail::reqStringList(p, "tracked_attachment_bundles");

    const detail::FieldTable e = top.reqTable("equilibrium");
    e.allowOnly({"force_tolerance", "settle_attempts", "settle_duration_s", "dislocation_translation_mm",
                 "dislocation_rotation_deg"});
    o.equilibrium.forceTolerance = e.reqPositive("force_tolerance");
    o.settleAttempts = detail::reqInteger(e, "settle_attempts", 0, 10);
    o.settleDuration_s = e.reqPositive("settle_duration_s");
    o.dislocationTranslation_m = 1e-3 * e.reqPositive("dislocation_translation_mm");
    o.dislocationRotation_rad = e.reqPositive("dislocation_rotation_deg") * (SimTK::Pi / 180);
    return st;
}

void checkLaxityStudy(const LaxityStudy& st) {
    const std::string who = "laxity study";
    for (const auto& [test, list] : st.angles_deg)
        for (double a : list) detail::requireInRange(a, 0, 120, who, "angles", "deg of flexion");
    const LaxityOptions& o = st.options;
    detail::requireInRange(o.loadSteps, 1, 200, who, "load steps", "");
    detail::requireInRange(o.apApplicationOffsetML_m, -0.05, 0.05, who, "ap_application_offset_ml", "m");
    detail::requireInRange(o.passiveMaxFlexion_deg, 1, 120, who, "passive max flexion", "deg");
    detail::requireInRange(o.passiveStep_deg, 0.01, 10, who, "passive step", "deg");
    detail::requirePositiveUpTo(o.passiveHalfCycle_s, 600, who, "passive half cycle", "s");
    detail::requirePositiveUpTo(o.equilibrium.forceTolerance, 1e3, who, "equilibrium tolerance", "N or N m");
    detail::requireInRange(o.settleAttempts, 0, 10, who, "settle attempts", "");
}

LaxitySuiteResults runLaxityStudy(const LaxityStudy& study, StopToken stop, const LaxityProgressFn& progress) {
    checkLaxityStudy(study);  // every front end's values, before any work
    const auto start = std::chrono::steady_clock::now();
    LaxitySuiteResults res;
    res.modelFile = study.modelFile;
    res.studyFile = study.studyFile;
    res.removedByConditions = study.conditions.removedBundles;
    res.literature = loadLaxityLiterature(study.literatureFile);

    const ModelSpec spec = loadChangedModel(study.modelFile, study.model, study.modelChanges, "model changes");
    for (const std::string& n : study.modelChanges.notes()) res.notes.push_back(n);
    const LaxityRig rig(prepareLaxitySpec(spec, study.conditions, study.studyFile + ": conditions.removed_bundles"));
    res.bundles = rig.bundleNames();

    auto anglesOf = [&](LaxityTest t) {
        const auto it = study.angles_deg.find(t);
        return it == study.angles_deg.end() ? std::vector<double>{} : it->second;
    };
    int total = 0;
    for (LaxityTest t : study.tests) total += t == LaxityTest::Passive ? 1 : int(anglesOf(t).size());
    LaxityProgress pr;
    pr.total = total;
    auto report = [&](const std::string& what, const std::string& warning) {
        if (!progress) return;
        pr.what = what;
        pr.warning = warning;
        progress(pr);
    };
    for (LaxityTest t : study.tests) {
        if (stop.requested()) break;
        if (t == LaxityTest::Passive) {
            report("passive flexion", "");
            res.passive = runPassiveFlexionPath(rig, study.options, stop);
            res.ranPassive = true;
            res.passiveMaxFlexion_deg = study.options.passiveMaxFlexion_deg;
            res.outcome.interrupted |= res.passive.interrupted;
            if (!res.passive.ok && !res.passive.interrupted) ++res.failedRuns;
            ++res.runs;
            ++pr.done;
            continue;
        }
        for (double a : anglesOf(t)) {
            if (stop.requested()) break;
            const std::string what = std::string(laxityTestName(t)) + " at " + std::to_string(int(a)) + " deg";
            report(what, "");
            res.curves.push_back(rig.runLoadTest(t, a, study.options, stop));
            const LoadCurve& c = res.curves.back();
            res.outcome.interrupted |= c.interrupted;
            ++res.runs;
            ++pr.done;
            if (!c.ok && !c.interrupted) {
                ++res.failedRuns;
                report(what, c.failure);
            }
        }
    }
    res.outcome.interrupted |= stop.requested();
    if (res.runs > 0 && res.failedRuns == res.runs) {
        res.outcome.failed = true;
        res.outcome.failure.cause = "every run failed";
    }
    res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
}

}  // namespace kneesim
