#pragma once
// PressureMaps: contact pressure maps (ContactPressureMap.h) at chosen
// instants of a finished run (KneeSim::scenarios):
//   configuration (a model, its states.sto, the instants: given times or the
//   peaks of the plateau forces / knee flexion) -> re-posed states ->
//   ContactPressureMap per instant -> writers, into one folder:
//     <label>.csv    one row per mesh triangle: triangle, area_m2, centroid in
//                    the mesh body and the plane body frames (m), the three
//                    vertices in the plane body frame (m, for drawing),
//                    pressure_Pa (sum over planes), pressure_<plane>_Pa,
//                    plane (index of the first plane carrying it, -1 none),
//                    plateau (its name; "a+b" if two carry it, "none")
//     <label>.json   time, reason, body names, the mesh body's pose in the
//                    plane body frame, per plane: force (N), centre of
//                    pressure (plane body frame, m), area (m^2), triangles,
//                    peak pressure (Pa); the planes' rectangles (footprints)
//     index.json     the maps written (label, time, reason, files)
// Only positions matter to the contact: each instant is the states.sto row
// nearest its time (the map's time is that row's), posed by StatesReplay.
#include "kneesim/ContactPressureMap.h"
#include "kneesim/KneeModel.h"
#include "kneesim/Report.h"
#include "kneesim/StatesReplay.h"
#include "kneesim/StoTable.h"

#include <string>
#include <vector>

namespace kneesim {

struct PressureMapInstant {
    std::string label;   ///< file stem (letters, digits, '_', '.', '-')
    std::string reason;  ///< "requested", "peak total contact force", ...
    double time_s = 0;
};

/// Instants at the largest total and per-plane normal force (labels
/// peak_total, peak_<plane>) over rows with time in [from_s, to_s]; none for a
/// series that stays at zero.
std::vector<PressureMapInstant> contactForcePeaks(StatesReplay& replay, double from_s, double to_s,
                                                  const std::string& labelPrefix = "");
/// The instant of largest knee flexion (tibiofemoral extension q at its
/// minimum, KneeModel::extensionQ) over [from_s, to_s]: label peak_flexion.
PressureMapInstant flexionPeak(StatesReplay& replay, double from_s, double to_s, const std::string& labelPrefix = "");

struct PressureMapRecord {
    PressureMapInstant instant;  ///< time_s: the row's
    std::vector<ContactPressurePlane> planes;
    double totalForce_N = 0, totalArea_m2 = 0, peakPressure_Pa = 0;
    std::string csvFile, jsonFile;  ///< names inside the folder
};

/// One map's two files into dir (created), atomically.
PressureMapRecord writeContactPressureMap(const ContactPressureMap& map, const CartilageContact& contact,
                                          const PressureMapInstant& instant, const std::string& dir);

/// Maps at every instant (rows nearest their times) into dir, then index.json.
std::vector<PressureMapRecord> writePressureMaps(StatesReplay& replay, const std::vector<PressureMapInstant>& instants,
                                                 const std::string& dir);

/// The section listing the maps (paths relative to the summary:
/// relDir/<label>.csv), added to a study's Report: Markdown only (a study's
/// JSON lists its maps in its own shape).
void addPressureMapsSection(Report& report, const std::vector<PressureMapRecord>& maps, const std::string& relDir,
                            const std::string& heading = "Contact pressure maps", int headingLevel = 2);

/// The same section as Markdown text, for a summary not yet written as a Report.
std::string pressureMapsMarkdown(const std::vector<PressureMapRecord>& maps, const std::string& relDir,
                                 const std::string& heading = "Contact pressure maps", int headingLevel = 2);

/// From a finished results folder: its states.sto and the model its
/// summary.json records ("model"). Times (s) or, with none, the force peaks
/// over the whole run (and the flexion peak). Writes into outDir (default:
/// resultsDir/pressure_maps). InputError (exit 2 in the program) for a folder
/// without states.sto or summary.json, a summary without "model", a model
/// that cannot be loaded or has no contact, a time outside the run.
std::vector<PressureMapRecord> writePressureMapsForResults(const std::string& resultsDir,
                                                           const std::vector<double>& times_s, std::string outDir = "");

}  // namespace kneesim
