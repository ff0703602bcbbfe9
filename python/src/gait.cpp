// The Chapter 5 gait study (GaitStudy.h), one knee: the study file, changed by
// the keyword arguments as kneesim-gait changes it (--ik, --grf,
// --external-loads, --mapping, --duration, --cycle-fraction), runGaitKnee(),
// and the knee's folder (writeGaitKneeResults) plus gait_cycle.json in `out`.
// The comparison of several knees stays with kneesim-gait / kneesim-gait-report.
#include "Bindings.h"

#include "kneesim/GaitStudy.h"
#include "kneesim/InputError.h"

#include <pybind11/stl.h>

#include <filesystem>

namespace kneesim::python {

namespace {

const std::vector<std::string> kOptions = {"study", "knee",           "model",   "set",      "remove",        "ik",
                                           "grf",   "external_loads", "mapping", "duration", "cycle_fraction"};

py::dict runGait(const std::string& out, const py::dict& kwargs, py::object progress) {
    const Options o(kwargs, kOptions);
    GaitStudy st = loadGaitStudy(o.get<std::string>("study").value_or(defaultGaitStudyFile()));
    if (const auto v = o.get<std::string>("ik")) st.ikFile = *v;
    if (const auto v = o.get<std::string>("grf")) st.grfFile = *v;
    if (const auto v = o.get<std::string>("external_loads")) st.externalLoadsFile = *v;
    if (const auto v = o.get<std::string>("mapping")) st.mappingFile = *v;
    if (const auto v = o.number("duration")) {
        if (!(*v > 0)) throw InputError("python", "duration", "expected a positive time after heel strike (s)");
        st.duration_s = *v;
    }
    if (const auto v = o.number("cycle_fraction")) {
        if (!(*v > 0 && *v <= 1)) throw InputError("python", "cycle_fraction", "expected a fraction in (0, 1]");
        st.cycleFraction = *v;
    }
    const std::string knee = o.get<std::string>("knee").value_or(st.knees.empty() ? "" : st.knees.front().name);
    st.knee(knee);  // InputError listing the knees, before any work
    if (const std::optional<ModelChoice> m = modelChoice(o.raw("model"), "model", out))
        for (GaitKnee& k : st.knees)
            if (k.name == knee) {
                k.modelFile = m->file;
                k.model = m->spec;
            }
    st.modelChanges = modelChangesOf(o.names("set"), o.names("remove"));

    InterruptibleRun guard(std::move(progress));
    py::dict d;
    StudyOutcome outcome;
    std::string report;
    double simulated = 0, wall = 0, copMax = 0, copMean = 0;
    {
        py::gil_scoped_release nogil;
        const GaitKneeResult r =
            runGaitKnee(st, knee, guard.token(),
                        {1, [&](const KneeModel&, const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                             guard.poll([&] { return windowProgress(s.getTime(), wall, w); });
                         }});
        writeGaitKneeResults(st, r, out);
        writeGaitCycleJson(st, r.trial.cycle, (std::filesystem::path(out) / "gait_cycle.json").string());
        outcome = r.outcome;
        report = gaitKneeConsoleReport(r);
        simulated = r.simulated_s;
        wall = r.wall_s;
        copMax = r.copDistanceMax_m;
        copMean = r.copDistanceMean_m;
    }
    guard.rethrowIfInterrupted();
    d["knee"] = knee;
    d["simulated_s"] = simulated;
    d["wall_s"] = wall;
    d["cop_distance_max_m"] = copMax;
    d["cop_distance_mean_m"] = copMean;
    d["report"] = report;
    d["outcome"] = outcomeDict(outcome);
    return d;
}

}  // namespace

void bindGait(py::module_& m) {
    m.def("default_gait_study_file", &defaultGaitStudyFile);
    m.def("_run_gait", &runGait, py::arg("out"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace kneesim::python
