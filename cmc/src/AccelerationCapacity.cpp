#include "kneesim/AccelerationCapacity.h"

#include "kneesim/MusclePath.h"
#include "kneesim/ThelenMuscle.h"

namespace kneesim {

AccelerationCapacity::AccelerationCapacity(KneeModel& model) : model_(model) {
    model.addKinematicKneeConstraints();
}

void AccelerationCapacity::compute(const SimTK::State& s, const std::vector<SimTK::UIndex>& tracked, Mode mode,
                                   SimTK::Matrix& capacity) const {
    const SimTK::SimbodyMatterSubsystem& matter = model_.matter();
    const SimTK::State* st = &s;
    if (mode == Mode::KneeConstrained && model_.hasKinematicKneeConstraints()) {
        work_ = s;
        model_.setKinematicKneeConstraintsEnabled(work_, true);
        st = &work_;
    }
    // calcAcceleration needs the articulated-body quantities of Stage::Dynamics.
    model_.system().realize(*st, SimTK::Stage::Dynamics);
    const int nm = model_.getNumMuscles();
    capacity.resize(int(tracked.size()), nm);
    bodyForces_.resize(matter.getNumBodies());
    mobilityForces_.resize(st->getNU());
    mobilityForces_ = 0;
    bodyForces_ = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    matter.calcAcceleration(*st, mobilityForces_, bodyForces_, udot0_, A_GB_);  // velocity terms only
    for (int m = 0; m < nm; ++m) {
        bodyForces_ = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
        model_.muscle(m).getPath().applyTension(matter, *st, 1.0, bodyForces_);
        matter.calcAcceleration(*st, mobilityForces_, bodyForces_, udot_, A_GB_);
        for (size_t k = 0; k < tracked.size(); ++k)
            capacity(int(k), m) = udot_[tracked[k]] - udot0_[tracked[k]];
    }
}

}  // namespace kneesim
