#pragma once
// LaxityStudy: the seed's Chapter 3 laxity suite as one study (KneeSim::scenarios):
//   configuration (a study file, models/studies/laxity.toml, plus command-line
//   changes) -> runLaxityStudy() -> LaxitySuiteResults -> writeLaxityReport()
//   (LaxityReport.h: .sto per test, summary.json, summary.md).
// The protocols themselves are LaxityProtocol.h; this file only decides which
// run, on which model, with which bundles removed or changed.
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityReport.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/StudyRun.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kneesim {

struct LaxityStudy {
    std::string studyFile;  ///< where this came from (for messages and the summary)
    std::string modelFile;  ///< the knee model (the study file's `model`, resolved)
    /// The published bands the results are marked against (the study file's
    /// `literature`, resolved; LaxityLiterature.h). Read by runLaxityStudy,
    /// before any work.
    std::string literatureFile;
    std::vector<LaxityTest> tests;
    std::map<LaxityTest, std::vector<double>> angles_deg;  ///< per load test
    LaxityConditions conditions;
    LaxityOptions options;
    /// When set, the knee model run instead of reading modelFile (a ModelSpec
    /// built or edited in memory, e.g. from Python); modelFile still names it.
    std::shared_ptr<const ModelSpec> model;
    /// Beyond the conditions: bundles removed (e.g. aACL, pACL) and changed
    /// (--remove, --set: ModelOverride.h).
    ModelChanges modelChanges;
};

/// models/studies/laxity.toml of the built-in models (defaultModelDirectory()).
std::string defaultLaxityStudyFile();

/// Read a laxity study file (every key required, unknown keys refused);
/// InputError naming the file, line and key otherwise.
LaxityStudy loadLaxityStudy(const std::string& path);

/// Called before each run (`what`, e.g. "ap at 30 deg") and, with `warning`
/// set, after a run that did not complete.
struct LaxityProgress {
    int done = 0, total = 0;
    std::string what, warning;
};
using LaxityProgressFn = std::function<void(const LaxityProgress&)>;

/// The ranges a laxity study can run, checked whoever filled it in (study
/// file, program options, Python): angles 0-120 deg, 1-200 load steps, the AP
/// offset within +-50 mm, passive flexion to 1-120 deg in 0.01-10 deg steps, a
/// half cycle up to 600 s, an equilibrium tolerance in (0, 1000], 0-10 settle
/// attempts. InputError naming the field and the range; runLaxityStudy calls it.
void checkLaxityStudy(const LaxityStudy& study);

/// Read the literature file and build the rig (InputError for a bad
/// literature file, model, bundle or change: before any work) and run every test at every angle; passive flexion as
/// options.passivePath says (runPassiveFlexionPath). `stop` is polled before
/// each load step, passive flexion angle (quasi-static path) and report
/// interval (dynamic); an interrupted study returns what it finished.
LaxitySuiteResults runLaxityStudy(const LaxityStudy& study, StopToken stop = {}, const LaxityProgressFn& progress = {});

}  // namespace kneesim
