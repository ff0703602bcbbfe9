#pragma once
// GaitAnalysis: what the seed measures on one knee's gait cycle (Chapter 5,
// Figures 43-50), from that knee's result folder (CmcRecorder.h's tables) and
// the cycle:
//   1. every coordinate of states.sto low-pass filtered, zero lag
//      (ZeroLagButterworth.h; the seed: second order, 6 Hz, "before the FHA"),
//      and the knee's model (built from its model file) re-posed from the
//      filtered values at every sample;
//   2. secondary kinematics over percent of the cycle: components of the tibia
//      pose in the femur frame X_FT (translation of the tibia origin in femur
//      axes; body-fixed rotation angles in the report's sequence, 3-1-2 for the
//      seed's joint), the same definition for every knee variant (a kinematic
//      knee has no secondary coordinates, only a pose);
//   3. per phase window: the finite helical axis (FiniteHelicalAxis.h) of the
//      tibia in the femur frame from the pose at the window's start to that at
//      its end (poses interpolated along the screw between samples), its
//      intersection with the femoral sagittal plane (through the femur origin,
//      normal from the report file), and the patellar tendon moment arm about
//      it at the window's middle (seed Eq 8, MomentArmAboutAxis.h);
//      the tendon's line of action is the resultant of unit forces along its
//      bundles (geometry, not tension: the kinematic knee has no ligaments, and
//      a slack tendon has a line but no tension), the bundles and their
//      attachments taken from the knee's model file, or from the report's
//      tendon-geometry model when the knee's model has no such bundles;
//   4. the listed muscles' forces (muscle_forces.sto, N), contact per plateau
//      in body weights (contact.sto; BodyWeight.h) and its centre of pressure
//      on two in-plane axes of the tibia frame (mm, NaN where the plateau
//      carries no more than the contact threshold), total contact in BW;
//   5. the path of each plateau's centre of pressure during stance (heel strike
//      to toe-off; CentreOfPressurePath.h);
//   6. excitation on/off per reference EMG muscle (mean excitation of its model
//      muscles; OnOffIntervals.h) against the reference table;
//   7. tracking (tracking.sto: mean |error|) and reserves (reserves.sto: RMS
//      and peak |reserve|) per tracked coordinate, over the cycle.
// Tables are sampled at states.sto's times (the windows' ends): muscle forces
// and contact are recorded there; excitations at the windows' starts (held over
// the window), so the value at a window's end is the row of that window.
// Only samples inside the cycle are analysed; the filter runs over the whole
// record so its edges lie outside them where the record allows.
#include "kneesim/BodyWeight.h"
#include "kneesim/CentreOfPressurePath.h"
#include "kneesim/FiniteHelicalAxis.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/OnOffIntervals.h"
#include "kneesim/PhaseValues.h"

#include <map>
#include <string>
#include <vector>

namespace kneesim {

/// gait_cycle.json of a gait results folder.
struct GaitCycleInfo {
    std::string source;
    std::string foot;
    double heelStrike_s = 0, toeOff_s = 0, nextHeelStrike_s = 0;
    double threshold_N = 0, bodyWeight_N = 0;
    double toeOff_percent() const { return 100 * (toeOff_s - heelStrike_s) / (nextHeelStrike_s - heelStrike_s); }
};
/// InputError naming the file and field for a missing or non-numeric field,
/// or events out of order (heel strike < toe-off < next heel strike).
GaitCycleInfo readGaitCycleJson(const std::string& path);

/// One secondary-kinematics series: a component of X_FT.
struct GaitKinematicComponent {
    std::string name;   ///< series name (report keys refer to it)
    int component = 0;  ///< 0-2: translation x, y, z (m); 3-5: the sequence's first, second, third angle (rad)
    double sign = 1;
    double scale = 1;  ///< SI -> the unit (1000 for mm, 180/pi for deg)
    std::string unit;
};

struct GaitPlateau {
    std::string name;            ///< contact.sto prefix (<name>_force, _cop_x ...)
    int apAxis = 0, mlAxis = 2;  ///< tibia-frame axes of anterior and lateral (0 x, 1 y, 2 z)
    double apSign = 1, mlSign = 1;
};

struct GaitEmgReference {
    std::string emg;                          ///< as the source names it
    std::vector<std::string> modelMuscles;    ///< excitations.sto columns averaged
    std::vector<PercentInterval> on_percent;  ///< the reference's on intervals
    double peak_percent = 0;
};

struct GaitAnalysisOptions {
    std::string source;  ///< the report file (errors name it)
    double lowPass_Hz = 6;
    int filterOrder = 2;
    int rotationSequence[3] = {2, 0, 1};       ///< body-fixed axes (0 x, 1 y, 2 z): the seed's 3-1-2
    SimTK::Vec3 sagittalPlaneNormal{0, 0, 1};  ///< femur frame
    std::vector<GaitKinematicComponent> kinematics;
    std::vector<std::string> muscles;  ///< forces reported (quadriceps, hamstrings)
    std::vector<GaitPlateau> plateaus;
    double contactThreshold_N = 10;
    std::string tendonGeometryModel;  ///< model file for the tendon bundles if a knee's model lacks them
    std::vector<PhaseWindow> phases;  ///< in order (the report file's [[analysis.phases]])
    std::vector<GaitEmgReference> emg;
    OnOffOptions onOff;
};

struct GaitPhaseAxis {
    PhaseWindow window;
    FiniteHelicalAxis axis;  ///< femur frame, m
    bool hasIntersection = false;
    SimTK::Vec3 intersection_m{0};  ///< femur frame
    double ptMomentArm_m = 0;       ///< NaN when the axis or the tendon line is undefined
};

struct GaitEmgComparison {
    GaitEmgReference reference;
    std::string series;  ///< its mean excitation's series: "excitation." + the EMG name, non-alphanumerics as '_'
    std::vector<PercentInterval> simulated;
    OnOffAgreement agreement;
    bool available = false;  ///< false: a model muscle is not in excitations.sto
};

struct GaitCoordinateTracking {
    std::string coordinate;
    double meanAbsError = 0, maxAbsError = 0;  ///< tracking.sto's unit (deg or m)
    double rmsReserve = 0, peakReserve = 0;    ///< N m or N; NaN without reserves.sto
};

struct GaitKneeAnalysis {
    std::string knee, modelFile, folder;
    ModelChanges modelChanges;                          ///< recorded in the knee's summary.json, applied to modelFile
    std::vector<double> time_s, percent;                ///< analysed samples (inside the cycle)
    double toeOff_percent = 0;                          ///< the cycle's toe-off (the "stance" window ends there)
    std::map<std::string, std::vector<double>> series;  ///< name -> values at the samples (units below)
    std::map<std::string, std::string> units;
    std::vector<std::string> seriesOrder;  ///< names in output order
    std::vector<GaitPhaseAxis> phases;
    std::map<std::string, CentreOfPressurePath> stancePaths;  ///< per plateau
    std::vector<GaitEmgComparison> emg;
    std::vector<GaitCoordinateTracking> tracking;
    std::vector<std::string> warnings;
    /// Series by name; InputError-free lookup: nullptr if absent.
    const std::vector<double>* find(const std::string& name) const;
};

/// The analysis above of the folder `folder` holding one knee's tables.
/// InputError naming the file and column for a missing table or column, time
/// that does not increase, a coordinate of the model that states.sto lacks, a
/// tendon bundle the geometry model lacks. A record that does not cover the
/// cycle is analysed where it does, with a warning (a failed run keeps what it computed).
GaitKneeAnalysis analyseGaitKnee(const std::string& knee, const std::string& modelFile, const std::string& folder,
                                 const GaitCycleInfo& cycle, const GaitAnalysisOptions& options);

}  // namespace kneesim
