// The Chapter 4 loading study (LoadingStudy.h): each condition's CMC run with
// its loads, written into out/<condition>/ (writeLoadingCondition), and the
// comparison (summary.json/md in out/) when the study's baseline and contrast
// both ran, as kneesim-loading does without --sensitivity.
#include "Bindings.h"

#include "kneesim/InputError.h"
#include "kneesim/LoadingReport.h"
#include "kneesim/LoadingStudy.h"

#include <pybind11/stl.h>

#include <filesystem>

namespace kneesim::python {

namespace {

const std::vector<std::string> kOptions = {"study", "model", "condition", "set", "remove", "duration"};

py::dict runLoading(const std::string& out, const py::dict& kwargs, py::object progress) {
    const Options o(kwargs, kOptions);
    LoadingStudy st = loadLoadingStudy(o.get<std::string>("study").value_or(defaultLoadingStudyFile()));
    std::vector<std::string> warnings;
    if (const auto d = o.number("duration")) {
        if (!(*d > 0)) throw InputError("python", "duration", "expected a positive simulated time (s)");
        st.flexion.duration_s = *d;
    }
    if (!(st.analysis.from_s < st.flexion.duration_s)) {  // kneesim-loading.cpp's main()
        warnings.push_back("duration is not beyond the analysed span's start (from_s = " +
                           std::to_string(st.analysis.from_s) + " s): the whole run is analysed");
        st.analysis.from_s = 0;
    }
    std::vector<std::string> names = o.names("condition");
    if (names.empty())
        for (const LoadingCondition& c : st.conditions) names.push_back(c.name);
    for (const std::string& n : names) st.condition(n);  // InputError before any run
    if (const std::optional<ModelChoice> m = modelChoice(o.raw("model"), "model", out)) {
        st.flexion.modelFile = m->file;
        st.flexion.model = m->spec;
    }
    const ModelChanges changes = modelChangesOf(o.names("set"), o.names("remove"));

    InterruptibleRun guard(std::move(progress));
    std::vector<LoadingConditionResult> results;
    py::list conditions;
    {
        py::gil_scoped_release nogil;
        for (const std::string& n : names) {
            results.push_back(runLoadingCondition(st, n, changes, guard.token(),
                                                  [&](const SimTK::State& s, const MuscleCmcWindow& w, double wall) {
                                                      guard.poll([&] {
                                                          py::dict d = windowProgress(s.getTime(), wall, w);
                                                          d["condition"] = n;
                                                          return d;
                                                      });
                                                  }));
            const LoadingConditionResult& r = results.back();
            writeLoadingCondition(st, r, (std::filesystem::path(out) / n).string(), /*allTables=*/true);
            for (const std::string& w : r.run.warnings) warnings.push_back(n + ": " + w);
            for (const std::string& w : r.analysisWarnings) warnings.push_back(n + ": " + w);
            if (r.run.outcome.failed || r.run.outcome.interrupted) break;
        }
        compareAndWriteLoading(st, results, out);
    }
    guard.rethrowIfInterrupted();
    for (const LoadingConditionResult& r : results) {
        py::dict c;
        c["condition"] = r.condition;
        c["simulated_s"] = r.run.simulated_s;
        c["wall_s"] = r.run.wall_s;
        c["cpu_in_windows_s"] = r.cpuInWindows_s;
        c["outcome"] = outcomeDict(r.run.outcome);
        conditions.append(c);
    }
    py::dict d;
    d["conditions"] = conditions;
    d["warnings"] = warnings;
    return d;
}

}  // namespace

void bindLoading(py::module_& m) {
    m.def("default_loading_study_file", &defaultLoadingStudyFile);
    m.def("_run_loading", &runLoading, py::arg("out"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace kneesim::python
