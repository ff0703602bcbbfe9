#pragma once
// LoadingAnalysis: what the seed measures on a knee-flexion run under load
// (Chapter 4, Dynamic Simulation), from states sampled once per CMC window:
//   1. every generalized coordinate and speed low-pass filtered, zero lag
//      (ZeroLagButterworth.h; the seed: second order, 6 Hz), and the model
//      re-posed from the filtered values;
//   2. secondary kinematics against flexion (Figure 35): anterior tibia
//      translation, internal rotation, superior patella translation (the
//      study names the coordinates), and their means over an extended and a
//      flexed band of flexion; excursion = extended mean - flexed mean;
//   3. the tibiofemoral finite helical axis (tibia in the femur frame) every
//      helical step of flexion, separately for the flexing and the extending
//      runs (HelicalAxesAlongAngle.h), and its intersection with the femoral
//      xy plane (Figure 37);
//   4. the patellar tendon moment arm about each axis (seed Eq 8,
//      MomentArmAboutAxis.h), the tendon's line of action the resultant of its
//      bundles' tensions (the model's patellarTendonBundles()) where flexion
//      crosses the step's middle level;
//   5. quadriceps activation (the mean of the listed muscles) against time
//      and the time of its peak (in the analysed span) relative to the
//      nearest flexion extreme of the whole filtered record (a local extremum,
//      or an end of the record that is a one-sided extremum within a tenth of
//      the flexion range of the record's extreme value: the task ends at peak
//      extension) (Figure 34: elastic slightly before
//      peak extension, inertial slightly after peak flexion).
// Only samples from `from_s` on are analysed (the first cycle settles), but
// the filter runs over the whole record so that its edge is outside them.
#include "kneesim/HelicalAxesAlongAngle.h"
#include "kneesim/KneeModel.h"

#include <string>
#include <vector>

namespace kneesim {

struct LoadingAnalysisOptions {
    double lowPass_Hz = 6;       ///< zero-lag cutoff
    int filterOrder = 2;         ///< per pass (the seed's "second-order")
    double helicalStep_deg = 5;  ///< FHA every this much flexion
    double from_s = 0;           ///< analyse samples from this time on
    std::string flexionCoordinate, anteriorCoordinate, internalRotationCoordinate, superiorPatellaCoordinate;
    std::vector<std::string> quadriceps;                              ///< muscles whose mean activation is timed
    double extendedBand_deg[2] = {0, 0}, flexedBand_deg[2] = {0, 0};  ///< [lo, hi] of flexion
};

/// One CMC window's end: the state's q, u and z (z holds the muscles'
/// activations; they are read back through the model, unfiltered).
struct LoadingSample {
    double time_s = 0;
    std::vector<double> q, u, z;
};
/// Copy what the analysis needs from a state (once per window: not a hot path).
LoadingSample sampleLoadingState(const SimTK::State& s);

struct PostureMeans {
    int samples = 0;        ///< how many filtered samples fell in the band
    double anterior_m = 0;  ///< mean anterior tibia translation
    double internalRotation_deg = 0;
    double superiorPatella_m = 0;
};

struct LoadingHelicalStep {
    AngleStepAxis step;                        ///< the FHA (femur frame) and its flexion levels
    double midTime_s = 0, midFlexion_deg = 0;  ///< where flexion crosses the step's middle level
    bool hasIntersection = false;              ///< with the femoral xy plane
    SimTK::Vec3 intersection_m{0};             ///< femur frame (z = 0)
    double ptMomentArm_m = 0;                  ///< Eq 8; NaN when the axis or the tendon line is undefined
};

struct LoadingAnalysis {
    bool analysed = false;  ///< false: no sample at or after from_s
    /// Filtered, from from_s on.
    std::vector<double> time_s, flexion_deg, anterior_m, internalRotation_deg, superiorPatella_m, quadriceps;
    std::vector<LoadingHelicalStep> axes;
    PostureMeans extended, flexed;
    /// Quadriceps timing: the time of the peak mean activation, of the chosen
    /// flexion extreme nearest to it, and lead = peak - extreme (s; < 0 before).
    double quadricepsPeak_s = 0, quadricepsEvent_s = 0, quadricepsLead_s = 0, quadricepsPeak = 0;
};

/// The analysis above. `event` is "extension" (time it against minimum
/// flexion) or "flexion" (maximum). `templateState` is any state of the model
/// (q, u and z are replaced by each sample's). InputError naming `origin`
/// for a coordinate or quadriceps muscle the model lacks; std::invalid_argument from the
/// filter for a record too short or a cutoff above Nyquist.
LoadingAnalysis analyseLoading(const KneeModel& model, const SimTK::State& templateState,
                               const std::vector<LoadingSample>& samples, const LoadingAnalysisOptions& options,
                               const std::string& event, const std::string& origin);

}  // namespace kneesim
