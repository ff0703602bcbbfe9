#pragma once
// GaitReport: the gait study's comparison across knee variants (seed Chapter 5,
// Figures 43-50), from result folders already written:
//   OUT/gait_cycle.json   {"foot","heel_strike_s","toe_off_s","next_heel_strike_s","threshold_N","body_weight_N"}
//   OUT/<knee>/           one knee's CMC tables (CmcRecorder.h)
// and a report file (models/studies/gait_report.toml documents every key):
// the analysis options (GaitAnalysis.h), the knees (name -> model file), the
// tracking limit and the comparison rows, each the seed's number with its
// source line and how kneesim's number is measured.
// Writes, atomically:
//   OUT/summary.md, OUT/summary.json  the table "quantity | seed | kneesim |
//       verdict", tracking and reserves per knee, the cycle and its threshold,
//       excitation on/off agreement with the reference EMG table, warnings;
//   OUT/<knee>/gait_series.sto        the analysed series over the cycle
//       (percent column first; kinematics, muscle forces, contact in BW,
//       centres of pressure, mean excitations per EMG muscle);
//   OUT/<knee>/gait_phases.sto        per phase window: FHA direction and
//       point, sagittal-plane intersection, PT moment arm (mm);
//   OUT/<knee>/pressure_maps/          contact pressure maps (PressureMaps.h)
//       at the report file's [[pressure_map]] instants, for knees with contact.
// Knees without a folder are skipped; rows that need them read "not run".
// The figures are the program's (tools/plot_gait.py on OUT).
#include "kneesim/GaitAnalysis.h"

#include <string>
#include <utility>
#include <vector>

namespace kneesim {

/// One row of the comparison (a [[comparison]] of the report file).
struct GaitComparisonSpec {
    std::string key, quantity, unit, source;
    std::string knee, against;  ///< against empty: the knee's own value, else knee - against
    /// A time series of GaitKneeAnalysis (e.g. "internal_rotation", "force.rectus_femoris",
    /// "contact_bw.medial"), "phase.<pt_moment_arm|intersection_x|intersection_y|intersection_z>"
    /// (per phase window, mm) or "stance_path.<plateau>.<ap_excursion|ml_excursion|ap_mean|ml_mean>" (mm).
    std::string series;
    std::string statistic;                ///< max | min | mean | phase_of_max (time series); max | min | mean (phase)
    PhaseWindow window;                   ///< percent of the cycle the statistic is taken over
    double seed = 0;                      ///< the seed's value (NaN when it gives only a direction or a phase)
    int seedDirection = 0;                ///< +1 / -1 when the seed gives only a direction
    std::vector<std::string> seedPhases;  ///< phase_of_max rows: the phases the seed names
};

/// Verdicts (the report file's [verdict]): "within 50 %" when
/// |kneesim - seed| <= within_fraction |seed|, else "same direction" when
/// kneesim and seed have one sign, else "off". A row with only a direction:
/// "same direction" or "off". phase_of_max rows: "same phase" or "off".
/// Unmeasurable: "not run" (a knee missing) or "n/a".
struct GaitVerdictRule {
    double withinFraction = 0.5;
};
std::string gaitVerdict(const GaitComparisonSpec& row, double kneesim, const GaitVerdictRule& rule);

/// A contact pressure map of every knee (the report file's [[pressure_map]]):
/// at the peak total contact force within one of the analysis phases.
struct GaitPressureMapSpec {
    std::string label;  ///< file stem, e.g. load_acceptance
    PhaseWindow window;
};

struct GaitReportConfig {
    std::string source;
    GaitAnalysisOptions analysis;
    std::vector<std::pair<std::string, std::string>> knees;  ///< name -> model file (resolved), by name
    std::string trackedCoordinate;  ///< whose tracking the limit applies to (e.g. knee_flexion)
    double trackingLimit = 2;       ///< mean |error| limit, tracking.sto units (deg)
    std::vector<GaitComparisonSpec> comparisons;
    GaitVerdictRule verdict;
    std::vector<GaitPressureMapSpec> pressureMaps;  ///< optional; none: no maps
};
/// models/studies/gait_report.toml of the model directory.
std::string defaultGaitReportFile();
/// Read and check the report file (unknown keys refused; InputError naming file, line, key).
GaitReportConfig readGaitReportFile(const std::string& path);

struct GaitReportInputs {
    std::string outDir;
    /// Knee name -> model file; empty: the report file's [knees] whose folder exists in outDir.
    std::vector<std::pair<std::string, std::string>> knees;
    std::string reportFile;
};

struct GaitComparisonRow {
    GaitComparisonSpec spec;
    double kneesim = 0;       ///< NaN when not measured
    std::string kneesimText;  ///< the number, or the phase name
    std::string verdict;
};

struct GaitReportResult {
    GaitCycleInfo cycle;
    std::vector<GaitKneeAnalysis> knees;
    std::vector<std::string> missingKnees;  ///< no folder, or a record that could not be analysed
    std::vector<std::string> notAnalysed;   ///< "knee: why" for the latter
    std::vector<GaitComparisonRow> rows;
};

/// The comparison rows from analysed knees (knees missing from `knees`: "not run").
std::vector<GaitComparisonRow> compareGaitKnees(const GaitReportConfig& config,
                                                const std::vector<GaitKneeAnalysis>& knees);

/// Analyse the knees present, compare, write the files above; returns what it wrote.
GaitReportResult writeGaitReport(const GaitReportInputs& inputs);

}  // namespace kneesim
