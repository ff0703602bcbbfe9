// What every run() binding shares (Bindings.h): a Ctrl-C as a study's stop
// request, the outcome as a dict, and keyword arguments read by name.
#include "Bindings.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelVariantFile.h"
#include "kneesim/MuscleCmc.h"

#include <pybind11/stl.h>

#include <filesystem>

namespace kneesim::python {

void InterruptibleRun::keepError() {
    pending_.emplace();  // takes the error (KeyboardInterrupt) out of the interpreter
    flag_.store(true, std::memory_order_relaxed);
}

py::dict windowProgress(double time_s, double wall_s, const MuscleCmcWindow& w) {
    py::dict d;
    d["time_s"] = time_s;
    d["wall_s"] = wall_s;
    d["target"] = w.target;
    d["value"] = w.value;
    d["error"] = w.error;
    return d;
}

void InterruptibleRun::rethrowIfInterrupted() {
    if (pending_) {
        py::error_already_set e = std::move(*pending_);
        pending_.reset();
        throw e;
    }
}

py::dict outcomeDict(const StudyOutcome& outcome) {
    py::dict d;
    d["interrupted"] = outcome.interrupted;
    d["failed"] = outcome.failed;
    d["failure_time_s"] =
        std::isnan(outcome.failure.time_s) ? py::object(py::none()) : py::float_(outcome.failure.time_s);
    d["failure_cause"] = outcome.failure.cause;
    return d;
}

double finiteArgument(const std::string& name, double v) {
    if (!std::isfinite(v)) throw InputError("python", name, "expected a finite number, got " + std::to_string(v));
    return v;
}

Options::Options(py::dict d, std::vector<std::string> known) : d_(std::move(d)) {
    const std::set<std::string> names(known.begin(), known.end());
    for (const auto& item : d_) {
        const std::string key = py::str(item.first);
        if (!names.count(key)) {
            std::string list;
            for (const std::string& n : known) list += (list.empty() ? "" : ", ") + n;
            throw InputError("python", key, "unknown keyword argument (expected one of: " + list + ")");
        }
    }
}

std::optional<double> Options::number(const std::string& key) const {
    const std::optional<double> v = get<double>(key);
    if (v) finiteArgument(key, *v);
    return v;
}

std::vector<std::string> Options::names(const std::string& key) const {
    if (d_.contains(key.c_str()) && py::isinstance<py::str>(d_[key.c_str()]))
        return {d_[key.c_str()].cast<std::string>()};
    return get<std::vector<std::string>>(key).value_or(std::vector<std::string>{});
}

py::object Options::raw(const std::string& key) const {
    if (!d_.contains(key.c_str())) return py::none();
    return d_[key.c_str()];
}

std::optional<ModelChoice> modelChoice(py::handle value, const std::string& keyword, const std::string& out) {
    if (value.is_none()) return std::nullopt;
    if (py::isinstance<py::str>(value)) {
        const std::string file = value.cast<std::string>();
        if (file.empty()) return std::nullopt;  // the study file's model
        return ModelChoice{file, nullptr};
    }
    if (py::isinstance<ModelSpec>(value)) {
        auto spec = std::make_shared<const ModelSpec>(value.cast<const ModelSpec&>());
        std::filesystem::create_directories(out);
        const std::string file = (std::filesystem::path(out) / "model.toml").string();
        writeModelVariant(*spec, file);
        return ModelChoice{file, std::move(spec)};
    }
    throw InputError("python", keyword,
                     "expected a model file's path or a kneesim.ModelSpec, got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
}

ModelChanges modelChangesOf(const std::vector<std::string>& set, const std::vector<std::string>& remove) {
    return parseModelChanges(set, remove, "set", "remove");
}

void Options::badType(const std::string& key) const {
    throw InputError("python", key,
                     "unexpected type " + std::string(py::str(py::type::of(d_[key.c_str()]).attr("__name__"))));
}

}  // namespace kneesim::python
