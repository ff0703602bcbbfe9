// The Chapter 3 laxity suite (LaxityStudy.h): the study file, changed by the
// keyword arguments exactly as kneesim-laxity changes it from its options,
// run, and written (writeLaxityReport) into `out`.
#include "Bindings.h"

#include "kneesim/InputError.h"
#include "kneesim/LaxityStudy.h"

#include <pybind11/stl.h>

namespace kneesim::python {

namespace {

struct LaxityArguments {
    std::string study, out;
    py::object model = py::none();  // a path or a ModelSpec
    std::vector<std::string> tests, remove, set;
    std::vector<double> angles;
    std::optional<int> steps, settleAttempts;
    std::optional<double> apOffset_mm, passiveMax_deg, tolerance;
    bool passiveDynamic = false;
};

// kneesim-laxity.cpp's main(), option by option.
LaxityStudy studyOf(const LaxityArguments& a) {
    LaxityStudy study = loadLaxityStudy(a.study.empty() ? defaultLaxityStudyFile() : a.study);
    if (const std::optional<ModelChoice> m = modelChoice(a.model, "model", a.out)) {
        study.modelFile = m->file;
        study.model = m->spec;
    }
    if (!a.tests.empty()) study.tests.clear();
    for (const auto& t : a.tests) study.tests.push_back(parseLaxityTest(t, "tests"));
    for (double v : a.angles) finiteArgument("angles", v);
    if (!a.angles.empty())
        for (auto& [test, list] : study.angles_deg) list = a.angles;
    study.modelChanges = modelChangesOf(a.set, a.remove);
    if (a.steps && *a.steps < 1) throw InputError("python", "steps", "expected at least 1 load step");
    if (a.settleAttempts && *a.settleAttempts < 0) throw InputError("python", "settle_attempts", "expected >= 0");
    if (a.tolerance && !(*a.tolerance > 0)) throw InputError("python", "tolerance", "expected a positive number");
    if (a.steps) study.options.loadSteps = *a.steps;
    if (a.apOffset_mm) study.options.apApplicationOffsetML_m = finiteArgument("ap_offset_ml_mm", *a.apOffset_mm) / 1000;
    if (a.passiveMax_deg)
        study.options.passiveMaxFlexion_deg = finiteArgument("passive_max_flexion", *a.passiveMax_deg);
    if (a.passiveDynamic) study.options.passivePath = LaxityOptions::PassivePath::Dynamic;
    if (a.tolerance) study.options.equilibrium.forceTolerance = finiteArgument("tolerance", *a.tolerance);
    if (a.settleAttempts) study.options.settleAttempts = *a.settleAttempts;
    return study;
}

py::dict runLaxity(const LaxityArguments& a, py::object progress) {
    InterruptibleRun guard(std::move(progress));
    LaxitySuiteResults res;
    const LaxityStudy study = studyOf(a);  // with the GIL: reads the model argument
    {
        py::gil_scoped_release nogil;
        res = runLaxityStudy(study, guard.token(), [&](const LaxityProgress& p) {
            guard.poll([&] {
                py::dict d;
                d["done"] = p.done;
                d["total"] = p.total;
                d["what"] = p.what;
                d["warning"] = p.warning;
                return d;
            });
        });
        writeLaxityReport(res, a.out);
    }
    guard.rethrowIfInterrupted();
    py::dict d;
    d["runs"] = res.runs;
    d["failed_runs"] = res.failedRuns;
    d["wall_s"] = res.wallSeconds;
    d["bundles"] = res.bundles;
    d["notes"] = res.notes;
    d["outcome"] = outcomeDict(res.outcome);
    return d;
}

}  // namespace

void bindLaxity(py::module_& m) {
    m.def("default_laxity_study_file", &defaultLaxityStudyFile);
    m.def(
        "_run_laxity",
        [](const std::string& out, const std::string& study, py::object model, const std::vector<std::string>& tests,
           const std::vector<double>& angles, const std::vector<std::string>& remove,
           const std::vector<std::string>& set, std::optional<int> steps, std::optional<double> apOffset,
           std::optional<double> passiveMax, std::optional<double> tolerance, std::optional<int> settleAttempts,
           bool passiveDynamic, py::object progress) {
            LaxityArguments a;
            a.out = out;
            a.study = study;
            a.model = model;
            a.tests = tests;
            a.angles = angles;
            a.remove = remove;
            a.set = set;
            a.steps = steps;
            a.apOffset_mm = apOffset;
            a.passiveMax_deg = passiveMax;
            a.tolerance = tolerance;
            a.settleAttempts = settleAttempts;
            a.passiveDynamic = passiveDynamic;
            return runLaxity(a, std::move(progress));
        },
        py::arg("out"), py::arg("study") = "", py::arg("model") = py::none(),
        py::arg("tests") = std::vector<std::string>{}, py::arg("angles") = std::vector<double>{},
        py::arg("remove") = std::vector<std::string>{}, py::arg("set") = std::vector<std::string>{},
        py::arg("steps") = py::none(), py::arg("ap_offset_ml_mm") = py::none(),
        py::arg("passive_max_flexion") = py::none(), py::arg("tolerance") = py::none(),
        py::arg("settle_attempts") = py::none(), py::arg("passive_dynamic") = false, py::arg("progress") = py::none());
}

}  // namespace kneesim::python
