#pragma once
// Laxity protocols of the seed's Chapter 3 ("Model Verification"), as a library
// any knee model built from data can be put through:
//  - passive flexion 0 -> max -> 0 deg, flexion prescribed in time, every other
//    tibiofemoral coordinate and the patella free (a forward simulation, so
//    hysteresis can show; undamped, it rings about the equilibrium path), or
//    the same path as quasi-static equilibria (QuasiStaticPassiveFlexion.h);
//  - anterior/posterior force (+-100 N), internal/external torque (+-5 N m) and
//    varus/valgus torque (+-10 N m) at fixed flexion angles: each starts from the
//    zero-load equilibrium of the free coordinates (the "neutral" configuration)
//    and is loaded in steps to the peak in both directions; each step is a
//    quasi-static equilibrium. Load directions are fixed in the femur frame and
//    follow the nominal flexion only (Figures 17, 19, 22):
//      AP force:  F = P (cos th, -sin th, 0)    (+ anterior)
//      IE torque: T = P (sin th,  cos th, 0)    (+ internal)
//      VV torque: T = P (cos th, -sin th, 0)    (+ varus = adduction)
//    th = flexion angle.
//  - ligament function (Figure 23): in each loaded state, each bundle's force
//    (AP) or moment about the tibia origin (IE, VV) on the tibia along the loaded
//    direction; the bundle resisting most at the peak is the primary restraint.
// Conditions (cadaver-like, seed Chapter 3): gravity off, the bundles the study
// names removed (the seed's ITB), muscles at their activation floor (the vastii
// act passively), femur fixed. Every number and name of the seed's protocol is
// in the study file (models/studies/laxity.toml, read by LaxityStudy.h); the
// bodies loaded and fixed are the model's knee bodies (KneeModel::femurBodyName,
// tibiaBodyName), so a differently named model (a left knee) runs unchanged.
#include "kneesim/ModelSpec.h"
#include "kneesim/StaticEquilibrium.h"
#include "kneesim/StoTable.h"
#include "kneesim/StudyRun.h"
#include "kneesim/TibiofemoralJoint.h"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace kneesim {

class KneeModel;
class BodyLoad;
class LigamentSet;

enum class LaxityTest { Passive, AnteriorPosterior, InternalExternal, VarusValgus };

/// "passive", "ap", "ie", "vv".
const char* laxityTestName(LaxityTest t);
/// Inverse of laxityTestName; InputError naming `origin` for anything else.
LaxityTest parseLaxityTest(const std::string& name, const std::string& origin);
/// The protocols' numbers. No defaults here: the seed's values are in
/// models/studies/laxity.toml (loadLaxityStudy); unset values are NaN (or 0
/// load steps) and are refused by the study reader, never used.
struct LaxityOptions {
    static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
    int loadSteps = 0;  ///< steps from zero to each peak
    double apPeakForce_N = kUnset;
    double iePeakTorque_Nm = kUnset;
    double vvPeakTorque_Nm = kUnset;
    /// AP force application point on the tibia (tibia frame, m) before the offset.
    SimTK::Vec3 apApplicationPoint_T{kUnset, kUnset, kUnset};
    /// Medial (-) / lateral (+) offset of that point (m), the seed's Figure 19 knob.
    double apApplicationOffsetML_m = kUnset;
    double passiveMaxFlexion_deg = kUnset;
    double passiveHalfCycle_s = kUnset;  ///< 0 -> max takes this long, and back
    double passiveReportInterval_s = kUnset;
    double integratorAccuracy = kUnset;
    /// How passive flexion is run: quasi-static equilibria every
    /// passiveStep_deg (QuasiStaticPassiveFlexion.h), or the forward sweep in
    /// time (runPassiveFlexion: half cycle, report interval, integrator accuracy).
    enum class PassivePath { QuasiStatic, Dynamic };
    PassivePath passivePath = PassivePath::QuasiStatic;
    double passiveStep_deg = kUnset;
    /// Passive flexion tracks the most posterior tibial attachment of these
    /// bundles (the seed's ACL point); absent bundles are skipped (an
    /// ACL-deficient knee tracks none).
    std::vector<std::string> passiveTrackedBundles;
    /// Where the quasi-static solver fails: how many damped dynamic settles
    /// (flexion held) to try before solving again, and how long each is.
    int settleAttempts = 0;
    double settleDuration_s = kUnset;
    /// A load step that moves the tibia further than this from its neutral
    /// (translation, m; any rotation, rad) has dislocated the knee: the curve
    /// fails there, even where the solver found an equilibrium (a knee without
    /// ligaments "converges" 370 mm away). Unset (NaN): no limit.
    double dislocationTranslation_m = kUnset;
    double dislocationRotation_rad = kUnset;
    EquilibriumOptions equilibrium;
    /// Not from the study file: called with every equilibrium found (load steps,
    /// flexion steps) and every report of the dynamic sweep (a program's --visualize).
    FrameObserver frame;
};

/// The cadaver-like conditions applied to the model description.
struct LaxityConditions {
    /// Bundles removed (the seed's ITB); each must exist in the model.
    std::vector<std::string> removedBundles;
};

/// One quasi-static loaded state.
struct LoadStep {
    double load = 0;  ///< N or N m, signed (+ anterior/internal/varus)
    bool converged = false;
    double residual = 0;      ///< max |generalized force| left (N or N m)
    double displacement = 0;  ///< primary: mm (AP, at the application point) or deg
    double coupledRotation_deg =
        0;  ///< AP: internal rotation change; IE: adduction change; VV: internal rotation change
    TibiofemoralCoordinates coordinates;
    double patellaTy_m = 0;
    std::vector<double> bundleComponent;  ///< per bundle, along the loaded direction (N or N m)
    double contactComponent = 0;          ///< the cartilage contact's share, same units
};

struct LoadCurve {
    LaxityTest test = LaxityTest::AnteriorPosterior;
    double flexion_deg = 0;
    bool ok = false;
    std::string failure;  ///< why it stopped, if it did
    TibiofemoralCoordinates neutral;
    std::vector<LoadStep> steps;  ///< ascending load, -peak .. 0 .. +peak
    bool interrupted = false;     ///< a stop request cut the load steps short

    /// Primary restraint at the peak in one direction (+1 or -1): the bundle
    /// whose component opposes the load most; empty if none resists.
    std::string primaryRestraint(int direction, const std::vector<std::string>& bundles) const;
    /// Displacement at the peak in a direction (NaN if not reached).
    double peakDisplacement(int direction) const;
};

struct PassiveFlexionResult {
    bool ok = false;
    std::string failure;
    StoTable table{"passive_flexion", {}};
    double maxStrain = 0;
    std::string maxStrainBundle;
    double maxStrainFlexion_deg = 0;
    std::string aclPointBundle;  ///< whose tibial attachment was tracked
    std::string method;          ///< how the path was run, for the summary
    bool interrupted = false;    ///< a stop request ended the motion early
};

/// The bundle whose tibial attachment passive flexion tracks: the most
/// posterior (smallest tibia-frame x) insertion among the bundles named in
/// `tracked` (LaxityOptions::passiveTrackedBundles); -1 if the set has none of them.
int trackedAttachmentBundle(const LigamentSet* ligaments, const std::vector<std::string>& tracked);

/// Apply the cadaver-like conditions to a model description: gravity off,
/// `conditions.removedBundles` removed (InputError naming `origin` for a bundle
/// the model lacks), muscles at their activation floor.
ModelSpec prepareLaxitySpec(ModelSpec spec, const LaxityConditions& conditions, const std::string& origin);

/// A knee model set up for the laxity protocols (built from a prepared spec).
class LaxityRig {
public:
    explicit LaxityRig(const ModelSpec& preparedSpec);
    ~LaxityRig();

    const KneeModel& model() const { return *model_; }
    /// The external load on the tibia (directions in the femur frame).
    const BodyLoad& load() const { return *load_; }
    std::vector<std::string> bundleNames() const;

    /// `stop` is polled before every load step (an interrupted curve keeps
    /// the steps solved so far, flagged).
    LoadCurve runLoadTest(LaxityTest test, double flexion_deg, const LaxityOptions& options, StopToken stop = {}) const;
    /// `stop` is polled at every report interval.
    PassiveFlexionResult runPassiveFlexion(const LaxityOptions& options, StopToken stop = {}) const;

    /// Zero-load equilibrium of the free coordinates at a flexion angle.
    EquilibriumResult solveNeutral(SimTK::State& s, double flexion_deg, const LaxityOptions& options) const;

    /// Equilibrium of the free coordinates at the state's flexion and load:
    /// the quasi-static solver, and where it stalls (a soft neutral zone with
    /// stiffening ligaments), a damped dynamic settle with flexion held, then the
    /// solver again from there.
    EquilibriumResult solveEquilibrium(SimTK::State& s, const LaxityOptions& options) const;

private:
    /// Integrate with flexion held at its current value and viscous damping on
    /// the free coordinates for `duration_s`; leaves u = 0.
    void settleDynamically(SimTK::State& s, double duration_s, const LaxityOptions& options) const;

    ModelSpec spec_;
    std::unique_ptr<KneeModel> model_;
    const BodyLoad* load_ = nullptr;
    std::shared_ptr<double> heldExtension_;  ///< target of the flexion-holding constraint
};

}  // namespace kneesim
