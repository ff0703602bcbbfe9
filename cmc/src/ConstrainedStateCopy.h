#pragma once
// ConstrainedStateCopy: a copy of the caller's State with some constraints
// switched on (or off) for an acceleration-level question, never touching the
// caller's State (seed Appendix C: constraints imposed "for the moment" of the
// capacity computation only).
//
// A full State copy allocates, and toggling a constraint re-realizes everything
// from Instance up. Both happen only when the caller's Instance-stage settings
// that matter here change (enabled constraints other than ours, prescribed
// motion, locks, sizes, topology); otherwise refresh() copies just time, q and u
// into the kept copy. Discrete variables and z (activations, fiber lengths) are
// not copied: accelerations per unit force do not depend on them.
#include <simbody/Simbody.h>

#include <vector>

namespace kneesim {

class ConstrainedStateCopy {
public:
    /// `enable` are switched on in the copy, `disable` off; all other constraints
    /// and motions follow the caller's State.
    ConstrainedStateCopy(const SimTK::MultibodySystem& system, const SimTK::SimbodyMatterSubsystem& matter,
                         std::vector<SimTK::Constraint> enable, std::vector<SimTK::Constraint> disable);

    /// The copy at s's time, q and u (s is realized to Instance here if needed).
    const SimTK::State& refresh(const SimTK::State& s);

private:
    bool sameInstanceSettings(const SimTK::State& s) const;

    const SimTK::MultibodySystem& system_;
    const SimTK::SimbodyMatterSubsystem& matter_;
    std::vector<SimTK::Constraint> enable_, disable_;
    std::vector<bool> ours_;  // per ConstraintIndex: set here, not followed
    SimTK::State copy_;
    bool valid_ = false;
};

}  // namespace kneesim
