#pragma once
// AccelerationCapacity: how much each muscle can accelerate the tracked
// coordinates, per newton of its tension (the matrix CMC's static optimization
// is linear in; seed Appendix C, Eq 16 with R f_mt the muscle term):
//   C(k, m) = d udot_k / d F_m,  udot from the equations of motion with only the
//             muscle's unit tension applied (gravity and other forces excluded;
//             velocity terms cancel by subtracting the zero-force response).
// Modes:
//  - Plain: the model as it is. With a compliant knee a vastii force only
//    accelerates the patella (the tendon must stretch first), so its capacity on
//    knee flexion is near zero: the reason the seed changed CMC.
//  - KneeConstrained: the seed's modification. The knee's kinematic
//    constraints (KneeModel::addKinematicKneeConstraints: secondary speeds held,
//    patellar tendon as a rod) are enabled for the computation only, on a copy
//    of the State, and the capacity is what a kinematic knee would give.
#include "kneesim/KneeModel.h"

#include <simbody/Simbody.h>

#include <vector>

namespace kneesim {

class AccelerationCapacity {
public:
    enum class Mode { Plain, KneeConstrained };

    /// Adds the knee constraints (disabled) to a 6-dof knee model; call before
    /// making states.
    explicit AccelerationCapacity(KneeModel& model);

    /// capacity is resized to tracked.size() x numMuscles. `s` is realized to
    /// Dynamics here if it is not yet. Mode::KneeConstrained works on an
    /// internal State copy, so `s` is never changed.
    void compute(const SimTK::State& s, const std::vector<SimTK::UIndex>& tracked, Mode mode,
                 SimTK::Matrix& capacity) const;

private:
    const KneeModel& model_;
    mutable SimTK::State work_;
    mutable SimTK::Vector_<SimTK::SpatialVec> bodyForces_;
    mutable SimTK::Vector mobilityForces_, udot_, udot0_;
    mutable SimTK::Vector_<SimTK::SpatialVec> A_GB_;
};

}  // namespace kneesim
