#pragma once
// StatesReplay: a recorded run turned back into States of its model, the one
// way every replay does it (the viewer, contact pressure maps, the gait
// analysis). A states table is states.sto as CmcRecorder writes it
// (<coordinate> = sign * q, <coordinate>_u, <muscle>.activation,
// <muscle>.fiber_length), or any .sto/.mot whose columns name some of the
// model's coordinates (an OpenSim IK .mot with inDegrees=yes: rotations in
// degrees). Columns are matched to the model once, at construction; other
// columns are ignored.
#include "kneesim/KneeModel.h"
#include "kneesim/StoTable.h"

#include <functional>
#include <string>
#include <vector>

namespace kneesim {

class StatesReplay {
public:
    /// Which of the model's coordinates the table must have: every one (a run
    /// of this model: an analysis must not silently use default values), or
    /// at least one (the viewer playing an IK file; the rest keep defaults).
    enum class Coverage { AllCoordinates, AnyCoordinate };

    /// InputError naming `path` when the table has no rows or lacks the
    /// coordinates `coverage` asks for (naming the first missing one).
    StatesReplay(const KneeModel& model, const StoTable& table, const std::string& path,
                 Coverage coverage = Coverage::AllCoordinates);
    /// The same from a file (InputError naming it if it does not exist).
    StatesReplay(const KneeModel& model, const std::string& path, Coverage coverage = Coverage::AllCoordinates);

    int numRows() const { return int(times_.size()); }
    double time(int row) const { return times_[row]; }
    double startTime() const { return times_.front(); }
    double endTime() const { return times_.back(); }
    const std::vector<double>& times() const { return times_; }
    /// The row nearest t; InputError naming `what` (e.g. the option) when t is
    /// not finite or outside [start, end] by more than 1e-9 s.
    int rowAt(double t_s, const std::string& what) const;
    /// The last row at or before t (the first for t before the start).
    int rowAtOrBefore(double t_s) const;

    /// Coordinates matched (in the model's order), with their values per row in
    /// the model's units (rad or m, the recorded convention: value = sign * q).
    int numCoordinatesMatched() const { return int(coords_.size()); }
    /// Replace each matched coordinate's series by f(series), e.g. a low-pass
    /// filter over the record (the gait analysis): f gets and returns one
    /// value per row.
    void transformCoordinates(const std::function<std::vector<double>(const std::vector<double>&)>& f);

    /// Set time, coordinates and (where recorded) speeds and muscle states of
    /// `s`, a State of the model; realizes nothing.
    void apply(int row, SimTK::State& s) const;
    /// Apply a row to the replay's own State and realize it to Position.
    const SimTK::State& pose(int row);

    const KneeModel& model() const { return model_; }
    const std::string& path() const { return path_; }

private:
    struct CoordinateSeries {
        int coordinate;  // index in model.coordinates()
        SimTK::QIndex q;
        SimTK::UIndex u;
        std::vector<double> value;  // model units, sign * q
        std::vector<double> speed;  // empty if not recorded
    };
    struct MuscleSeries {
        int muscle;
        std::vector<double> activation, fiberLength_m;  // each empty if not recorded
    };
    const KneeModel& model_;
    std::string path_;
    std::vector<double> times_;
    std::vector<CoordinateSeries> coords_;
    std::vector<MuscleSeries> muscles_;
    SimTK::State state_;
};

}  // namespace kneesim
