#include "kneesim/TrackedTrajectory.h"

#include <stdexcept>

namespace kneesim {

TrackedTrajectory::TrackedTrajectory(const std::string& path, const std::vector<CoordinateColumn>& columns,
                                     const TimeSeriesOptions& options)
    : path_(path) {
    std::vector<std::string> labels;
    for (const auto& c : columns) labels.push_back(c.label);
    TimeSeriesColumns data = readTimeSeriesColumns(path, labels, options);
    startTime_s_ = data.time_s.front();
    endTime_s_ = data.time_s.back();
    fileInDegrees_ = data.inDegrees;
    // Degrees end here, at the file's edge (the filter is linear, so before or
    // after it makes no difference).
    for (size_t c = 0; c < columns.size(); ++c)
        if (data.inDegrees && columns[c].kind == CoordinateKind::Rotational)
            for (double& v : data.values[c]) v *= SimTK::Pi / 180;
    for (size_t c = 0; c < columns.size(); ++c) {
        labels_.push_back(columns[c].label);
        targets_.push_back(splineThroughColumn(data, int(c)));
    }
}

std::shared_ptr<const SimTK::Function> TrackedTrajectory::target(const std::string& label) const {
    for (size_t c = 0; c < labels_.size(); ++c)
        if (labels_[c] == label) return targets_[c];
    throw std::out_of_range("TrackedTrajectory '" + path_ + "': column '" + label + "' was not requested");
}

}  // namespace kneesim
