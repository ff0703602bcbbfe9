#include "kneesim/StatesReplay.h"

#include "kneesim/InputError.h"
#include "kneesim/ThelenMuscle.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace kneesim {

namespace {

std::string seconds(double t) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", t);
    return b;
}

StoTable readStates(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw InputError(path, "file", "no such states file");
    return readStoFile(path);
}

}  // namespace

StatesReplay::StatesReplay(const KneeModel& model, const std::string& path, Coverage coverage)
    : StatesReplay(model, readStates(path), path, coverage) {}

StatesReplay::StatesReplay(const KneeModel& model, const StoTable& t, const std::string& path, Coverage coverage)
    : model_(model), path_(path) {
    if (t.numRows() == 0) throw InputError(path, "rows", "the table has no rows to replay");
    std::map<std::string, int> column;
    for (int c = 0; c < t.numColumns(); ++c) column[t.labels()[c]] = c;
    auto series = [&](int c, double scale) {
        std::vector<double> v(t.numRows());
        for (int r = 0; r < t.numRows(); ++r) v[r] = t.row(r)[c] * scale;
        return v;
    };
    state_ = model.initialState();
    const auto& coords = model.coordinates();
    for (int i = 0; i < int(coords.size()); ++i) {
        const KneeModel::Coordinate& k = coords[i];
        const auto it = column.find(k.name);
        if (it == column.end()) {
            if (coverage == Coverage::AllCoordinates)
                throw InputError(path, "column " + k.name,
                                 "missing: the model's coordinate (is this a run of " + model.spec().sourceFile + "?)");
            continue;
        }
        // Rotations of a table in degrees (OpenSim's inDegrees=yes) in rad.
        const double scale = t.inDegrees() && k.rotational ? SimTK::Pi / 180 : 1.0;
        CoordinateSeries s{i, model.qIndex(state_, k), model.uIndex(state_, k), series(it->second, scale), {}};
        if (const auto su = column.find(k.name + "_u"); su != column.end()) s.speed = series(su->second, scale);
        coords_.push_back(std::move(s));
    }
    if (coords_.empty())
        throw InputError(path, "columns",
                         "no column names a coordinate of the model " + model.spec().sourceFile + " (expected e.g. " +
                             (coords.empty() ? std::string("-") : coords.front().name) + "): is it the run's model?");
    for (int m = 0; m < model.getNumMuscles(); ++m) {
        const std::string& n = model.muscle(m).getParams().name;
        MuscleSeries ms{m, {}, {}};
        if (const auto it = column.find(n + ".activation"); it != column.end()) ms.activation = series(it->second, 1);
        if (const auto it = column.find(n + ".fiber_length"); it != column.end())
            ms.fiberLength_m = series(it->second, 1);
        if (!ms.activation.empty() || !ms.fiberLength_m.empty()) muscles_.push_back(std::move(ms));
    }
    times_.resize(t.numRows());
    for (int r = 0; r < t.numRows(); ++r) times_[r] = t.time(r);
}

int StatesReplay::rowAt(double t, const std::string& what) const {
    const double t0 = startTime(), t1 = endTime();
    if (!std::isfinite(t) || t < t0 - 1e-9 || t > t1 + 1e-9)
        throw InputError(what, seconds(t) + " s",
                         "outside the run: " + path_ + " covers " + seconds(t0) + " to " + seconds(t1) + " s");
    int best = 0;
    for (int r = 1; r < numRows(); ++r)
        if (std::abs(times_[r] - t) < std::abs(times_[best] - t)) best = r;
    return best;
}

int StatesReplay::rowAtOrBefore(double t) const {
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    return it == times_.begin() ? 0 : int(it - times_.begin()) - 1;
}

void StatesReplay::transformCoordinates(const std::function<std::vector<double>(const std::vector<double>&)>& f) {
    for (CoordinateSeries& c : coords_) {
        std::vector<double> v = f(c.value);
        if (v.size() != c.value.size())
            throw std::logic_error("StatesReplay::transformCoordinates: a series changed its length");
        c.value = std::move(v);
    }
}

void StatesReplay::apply(int row, SimTK::State& s) const {
    const auto& coords = model_.coordinates();
    s.setTime(times_[row]);
    for (const CoordinateSeries& c : coords_) {
        const double sign = coords[c.coordinate].sign;  // value = sign * q
        s.updQ()[c.q] = sign * c.value[row];
        if (!c.speed.empty()) s.updU()[c.u] = sign * c.speed[row];
    }
    for (const MuscleSeries& m : muscles_) {
        if (!m.activation.empty()) model_.muscle(m.muscle).setActivation(s, m.activation[row]);
        if (!m.fiberLength_m.empty()) model_.muscle(m.muscle).setFiberLength(s, m.fiberLength_m[row]);
    }
}

const SimTK::State& StatesReplay::pose(int row) {
    apply(row, state_);
    model_.system().realize(state_, SimTK::Stage::Position);
    return state_;
}

}  // namespace kneesim
