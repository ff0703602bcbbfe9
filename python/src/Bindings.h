#pragma once
// What the binding files of the Python module kneesim share: one bind function
// per area (module.cpp calls them in order) and the helpers every run() binding
// uses. The bindings are thin: they fill a study's configuration from keyword
// arguments the way the programs fill it from their options (scenarios/programs/kneesim-*.cpp),
// call the study's run() with the GIL released, and call its writers; the
// package (python/kneesim/__init__.py) reads the written tables and summary.
#include "kneesim/ModelOverride.h"
#include "kneesim/StudyRun.h"

#include <pybind11/pybind11.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace kneesim {
struct MuscleCmcWindow;
}

namespace kneesim::python {

namespace py = pybind11;

void bindErrors(py::module_& m);
void bindTables(py::module_& m);
void bindModel(py::module_& m);
void bindLaxity(py::module_& m);
void bindKneeFlexion(py::module_& m);
void bindLoading(py::module_& m);
void bindGait(py::module_& m);

/// A stop request for a study's run() that a Ctrl-C sets, and the user's
/// progress callback. The run polls the token between units of work; poll()
/// (called from the run's progress callback, GIL released) takes the GIL for a
/// moment to let Python's signal handlers run and to call `progress` with the
/// dict `make()` builds. A KeyboardInterrupt, or an exception from `progress`,
/// stops the run; it is kept and raised again by rethrowIfInterrupted() once
/// the run has returned and its results are written. Create and destroy it
/// with the GIL held.
class InterruptibleRun {
public:
    explicit InterruptibleRun(py::object progress = py::none()) : progress_(std::move(progress)) {}
    StopToken token() const { return StopToken(&flag_); }
    template <class MakeArgs>
    void poll(MakeArgs&& make) {
        if (flag_.load(std::memory_order_relaxed)) return;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) return keepError();
        if (progress_.is_none()) return;
        try {
            progress_(make());
        } catch (py::error_already_set& e) {
            pending_.emplace(std::move(e));
            flag_.store(true, std::memory_order_relaxed);
        }
    }
    /// Throws the kept Python error, if any. Needs the GIL.
    void rethrowIfInterrupted();

private:
    void keepError();  ///< takes the interpreter's current error, sets the stop flag
    std::atomic<bool> flag_{false};
    py::object progress_;
    std::optional<py::error_already_set> pending_;
};

/// A CMC run's progress for the user's callback: {"time_s" (the window's
/// end), "wall_s" (so far), "target", "value", "error" (per tracked
/// coordinate, in tracking.sto's order; rad or m)}. Needs the GIL.
py::dict windowProgress(double time_s, double wall_s, const MuscleCmcWindow& w);

/// The outcome of a run as the package's Result sees it:
/// {"interrupted", "failed", "failure_time_s" (None if none), "failure_cause"}.
py::dict outcomeDict(const StudyOutcome& outcome);

/// InputError naming the keyword argument unless v is finite (Python floats
/// may be nan or inf; the programs' option checks refuse them too).
double finiteArgument(const std::string& name, double v);

/// A run's `model` keyword: a model file's path, or a ModelSpec (the Python
/// object a user loaded and changed). A ModelSpec is written into `out` as
/// model.toml (a variant of the file it was read from: ModelVariantFile.h), so
/// the results folder names a file that rebuilds the model that ran.
struct ModelChoice {
    std::string file;
    std::shared_ptr<const ModelSpec> spec;  ///< null for a path
};
/// Nothing for None; InputError naming `keyword` for any other type. Needs the GIL.
std::optional<ModelChoice> modelChoice(py::handle value, const std::string& keyword, const std::string& out);

/// The `set` and `remove` keywords (one string or a list each), as the
/// programs' --set and --remove (ModelOverride.h).
ModelChanges modelChangesOf(const std::vector<std::string>& set, const std::vector<std::string>& remove);

/// Keyword arguments of a run() binding, read by name; an unknown name or a
/// value of the wrong type is an InputError naming it (a typo must not be
/// silently ignored, as in the model files).
class Options {
public:
    Options(py::dict d, std::vector<std::string> known);
    /// The value of `key` converted to T, if given (and not None).
    template <class T>
    std::optional<T> get(const std::string& key) const {
        if (!d_.contains(key.c_str()) || d_[key.c_str()].is_none()) return std::nullopt;
        try {
            return d_[key.c_str()].template cast<T>();
        } catch (const py::cast_error&) {
            badType(key);
        }
        return std::nullopt;
    }
    /// A finite float (finiteArgument), if given.
    std::optional<double> number(const std::string& key) const;
    /// One string or a list of them; empty if not given.
    std::vector<std::string> names(const std::string& key) const;
    /// The value as given (None if not given).
    py::object raw(const std::string& key) const;

private:
    [[noreturn]] void badType(const std::string& key) const;
    py::dict d_;
};

}  // namespace kneesim::python
