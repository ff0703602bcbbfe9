// The Chapter 4 knee-flexion task under CMC (KneeFlexionStudy.h): the study
// file, changed by the keyword arguments as kneesim-cmc changes it from its
// options (same names, dashes as underscores), run, and written
// (writeKneeFlexionResults) into `out`.
#include "Bindings.h"

#include "kneesim/InputError.h"
#include "kneesim/KneeFlexionStudy.h"
#include "kneesim/ModelOverride.h"

#include <pybind11/stl.h>

namespace kneesim::python {

namespace {

const std::vector<std::string> kOptions = {"study",      "model",         "duration",
                                           "capacity",   "passive_path",  "window",
                                           "optimizer",  "linear_path",   "activation_change_time",
                                           "accuracy",   "min_flexion",   "max_flexion",
                                           "frequency",  "ankle",         "kp",
                                           "kv",         "ankle_kp",      "ankle_kv",
                                           "reserve",    "targets",       "prescribe",
                                           "low_pass",   "external_load", "load_body",
                                           "load_force", "load_point",    "load_torque",
                                           "load_frame", "set",           "remove"};

// kneesim-cmc.cpp's declareOptions() and main(), option by option.
KneeFlexionStudy studyOf(const Options& o, const std::string& out) {
    KneeFlexionStudy st = loadKneeFlexionStudy(o.get<std::string>("study").value_or(defaultKneeFlexionStudyFile()));
    KneeFlexionTaskOptions& task = st.task;
    auto setNumber = [&](const char* key, double& field) {
        if (const auto v = o.number(key)) field = *v;
    };
    if (const std::optional<ModelChoice> m = modelChoice(o.raw("model"), "model", out)) {
        st.modelFile = m->file;
        st.model = m->spec;
    }
    setNumber("duration", st.duration_s);
    if (!(st.duration_s > 0)) throw InputError("python", "duration", "expected a positive simulated time (s)");
    if (const auto v = o.get<std::string>("capacity")) {
        if (*v != "constrained" && *v != "coupled" && *v != "plain")
            throw InputError("python", "capacity", "expected constrained, coupled or plain, got '" + *v + "'");
        st.capacity = *v;
    }
    if (const auto v = o.get<std::string>("passive_path")) st.passivePathFile = *v;
    setNumber("window", st.settings.window_s);
    if (const auto v = o.get<std::string>("optimizer")) {
        if (*v != "exact" && *v != "ipopt")
            throw InputError("python", "optimizer", "expected exact or ipopt, got '" + *v + "'");
        st.settings.ipoptOnly = *v == "ipopt";
    }
    if (const auto v = o.get<bool>("linear_path")) st.settings.predictPathAcceleration = !*v;
    setNumber("activation_change_time", st.settings.activationChangeTime_s);
    setNumber("accuracy", st.settings.integratorAccuracy);
    setNumber("min_flexion", task.minFlexion_deg);
    setNumber("max_flexion", task.maxFlexion_deg);
    setNumber("frequency", task.frequency_Hz);
    setNumber("ankle", task.ankleAngle_deg);
    setNumber("kp", task.kneeKp);
    setNumber("kv", task.kneeKv);
    setNumber("ankle_kp", task.ankleKp);
    setNumber("ankle_kv", task.ankleKv);
    setNumber("reserve", task.reserveOptimalForce_Nm);
    if (const auto v = o.get<std::string>("targets")) st.targetsFile = *v;
    if (const auto v = o.get<std::map<std::string, std::string>>("prescribe"))
        for (const auto& [name, file] : *v) st.prescribedFiles[name] = file;
    setNumber("low_pass", st.lowPass_Hz);
    if (const auto file = o.get<std::string>("external_load")) {
        KneeFlexionExternalLoad load;
        load.file = *file;
        load.body = o.get<std::string>("load_body").value_or("");
        load.columns.forceIdentifier = o.get<std::string>("load_force").value_or("load_v");
        load.columns.pointIdentifier = o.get<std::string>("load_point").value_or("load_p");
        load.columns.torqueIdentifier = o.get<std::string>("load_torque").value_or("");
        const std::string frame = o.get<std::string>("load_frame").value_or("ground");
        if (frame != "ground" && frame != "body")
            throw InputError("python", "load_frame", "expected ground or body, got '" + frame + "'");
        load.columns.forceExpressedIn = load.columns.pointExpressedIn =
            frame == "body" ? LoadFrame::Body : LoadFrame::Ground;
        st.externalLoad = load;
    }
    // kneesim-cmc's --set and --remove (applied before the model is built).
    st.modelChanges = modelChangesOf(o.names("set"), o.names("remove"));
    return st;
}

py::dict runKneeFlexion(const std::string& out, const py::dict& kwargs, py::object progress) {
    const Options o(kwargs, kOptions);
    InterruptibleRun guard(std::move(progress));
    py::dict d;
    std::vector<std::string> warnings;
    std::string report;
    StudyOutcome outcome;
    double simulated = 0, wall = 0;
    const KneeFlexionStudy st = studyOf(o, out);
    {
        py::gil_scoped_release nogil;
        const KneeFlexionResult r = runKneeFlexionStudy(
            st, guard.token(), {1, [&](const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                                    guard.poll([&] { return windowProgress(s.getTime(), wall, w); });
                                }});
        writeKneeFlexionResults(st, r, out);
        warnings = r.warnings;
        report = kneeFlexionConsoleReport(r);
        outcome = r.outcome;
        simulated = r.simulated_s;
        wall = r.wall_s;
    }
    guard.rethrowIfInterrupted();
    d["simulated_s"] = simulated;
    d["wall_s"] = wall;
    d["warnings"] = warnings;
    d["report"] = report;
    d["outcome"] = outcomeDict(outcome);
    return d;
}

}  // namespace

void bindKneeFlexion(py::module_& m) {
    m.def("default_knee_flexion_study_file", &defaultKneeFlexionStudyFile);
    m.def("_knee_flexion_options", [] { return kOptions; });
    m.def("_run_knee_flexion", &runKneeFlexion, py::arg("out"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace kneesim::python
