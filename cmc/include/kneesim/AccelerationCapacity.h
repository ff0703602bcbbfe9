#pragma once
// AccelerationCapacity: how much each muscle can accelerate the tracked
// coordinates, per newton of its tension (the matrix CMC's static optimization
// is linear in; seed Appendix C, Eq 16 with R f_mt the muscle term):
//   C(k, m) = d udot_k / d F_m   (rad/s^2 per N, or m/s^2 per N for a
//             translational coordinate), udot from the equations of motion with
//             only the muscle's unit tension applied (gravity, velocity terms and
//             other forces excluded: they do not depend on F_m).
//
// How (compute): the constrained equations of motion are linear in the
// generalized force, udot_c(f) = R f with
//   R = M^-1 - M^-1 ~G (G M^-1 ~G)^+ G M^-1        (G: enabled constraints),
// so the tracked rows R_k are formed once per call (calcMInv, calcG, one LDL^T
// of the m x m matrix W = G M^-1 ~G), mapped to body space once (J ~R_k, one
// multiplyBySystemJacobian per tracked coordinate), and each muscle costs its
// path geometry and body forces F_m (MusclePath::applyTension) and a dot
// product per body: C(k, m) = R_k ~J F_m = sum_b ~(J_b ~R_k) F_m,b.
// computeReference() is the direct form, one calcAcceleration per muscle minus
// the zero-force response; the two agree to 1e-12 relative
// (tests/test_acceleration_capacity.cpp). 44 muscles, one tracked coordinate:
// ~0.16 ms instead of ~5.3 ms with the knee constraints
// (tests/bench_acceleration_capacity.cpp).
//
// Modes (the seed's reason for modifying CMC: "a change in vastii force will not
// affect patellar tendon loading instantaneously, since the ligament must first
// change length"):
//  - Plain: the model as it is. With a compliant knee a vastii force only
//    accelerates the patella (the tendon must stretch first), so its capacity on
//    knee flexion is zero.
//  - KneeConstrained: KneeModel::addKinematicKneeConstraints enabled for the
//    computation only, on a State copy: the five secondary tibiofemoral speeds
//    held constant and the patellar tendon a rod. Equals a kinematic knee whose
//    secondaries stay where they are; against the passive-envelope kinematic
//    knee (secondaries moving with flexion) quadriceps capacities are 0.69-0.78
//    of its values.
//  - KneeCoupled: PassivePathKneeCoupling enabled instead (needs the table at
//    construction): the secondary speeds and the patella move with the flexion
//    speed along the kinematic-knee table's passive path,
//      u_i = (d q_i / d extension)(q_e) u_e = (d q_i / d flexion) * flexion speed,
//    so the capacities are those of that kinematic knee at the same posture:
//    the same velocity Jacobian, equal to rounding when the posture is on the
//    table's path (the issue asked for 10 %).
// On a model without a 6-dof knee (the kinematic knee) every mode is Plain: the
// knee is already kinematic.
#include "kneesim/KinematicKnee.h"
#include "kneesim/KneeModel.h"

#include <simbody/Simbody.h>

#include <memory>
#include <vector>

namespace kneesim {

class AccelerationCapacity {
public:
    enum class Mode { Plain, KneeConstrained, KneeCoupled };

    /// Adds the knee constraints (disabled) to a 6-dof knee model; call before
    /// making states. Mode::KneeCoupled is then unavailable (throws).
    explicit AccelerationCapacity(KneeModel& model);
    /// Also adds PassivePathKneeCoupling (disabled) from `passivePath`, e.g.
    /// loadKinematicKneeTable("models/lower_limb/kinematic_knee.csv").
    AccelerationCapacity(KneeModel& model, const KinematicKneeTable& passivePath);
    /// A copy shares the model's constraints and gets fresh workspaces.
    AccelerationCapacity(const AccelerationCapacity& other);
    ~AccelerationCapacity();

    /// capacity is resized to tracked.size() x numMuscles. Mode::Plain (or a
    /// model without a 6-dof knee) realizes `s` to Dynamics here if it is not
    /// yet, as before; the constrained modes realize `s` to Instance only and
    /// work on an internal State copy, so `s` is never changed otherwise.
    /// No allocation after the first call as long as sizes and s's
    /// Instance-stage settings stay the same, other than inside Simbody's
    /// operators (realize, calcMInv, calcG), which allocate temporaries of
    /// their own (~260-320 per call; the reference path ~11000-19000). Not
    /// thread-safe (the workspaces are the object's): one object per thread.
    void compute(const SimTK::State& s, const std::vector<SimTK::UIndex>& tracked, Mode mode,
                 SimTK::Matrix& capacity) const;

    /// The same matrix the direct way (for tests and benchmarks): a fresh State
    /// copy per call, s realized to Dynamics, and 1 + numMuscles calls of
    /// SimbodyMatterSubsystem::calcAcceleration.
    void computeReference(const SimTK::State& s, const std::vector<SimTK::UIndex>& tracked, Mode mode,
                          SimTK::Matrix& capacity) const;

    bool hasKneeCoupling() const { return !kneeCoupling_.empty(); }
    /// The PassivePathKneeCoupling handle (empty without a table), e.g. to enable
    /// it on one's own State copy.
    const std::vector<SimTK::Constraint>& kneeCouplingConstraints() const { return kneeCoupling_; }

private:
    struct Workspace;
    void initWorkspace();
    /// s itself (Plain, or no 6-dof knee) or the mode's refreshed State copy.
    const SimTK::State& stateFor(const SimTK::State& s, Mode mode) const;

    const KneeModel& model_;
    std::vector<SimTK::Constraint> kneeCoupling_;  // PassivePathKneeCoupling, 0 or 1
    std::unique_ptr<Workspace> ws_;
};

}  // namespace kneesim
