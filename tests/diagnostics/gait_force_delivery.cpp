// gait_force_delivery: does each CMC window of the gait study deliver the
// tendon forces its optimization asked for (the knee's achieved
// acceleration in loading response is not the planned one)?
//
// Runs one knee of the gait study as kneesim-gait does (runGaitKnee) and, at
// every window's end, compares each muscle's tendon force with the window's
// desiredForce_N (MuscleCmcWindow: the force the optimization asked for at
// the window's end). Prints CSV rows: time, percent of the cycle, muscle,
// desired and delivered force (N), for the muscles whose gap exceeds 5 % of
// the desired force and 20 N, plus per window the largest gap.
// A diagnostic, not a study. Usage: gait_force_delivery [STUDY] [KNEE] [CYCLE_FRACTION]
#include "kneesim/GaitStudy.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

using namespace kneesim;

namespace {

int run(int argc, char** argv) {
    const std::string studyFile = argc > 1 ? argv[1] : defaultGaitStudyFile();
    const std::string knee = argc > 2 ? argv[2] : "intact";
    GaitStudy st = loadGaitStudy(studyFile);
    st.cycleFraction = argc > 3 ? std::stod(argv[3]) : 0.2;
    double heelStrike_s = findStudyGaitCycle(st).start_s, cycle_s = findStudyGaitCycle(st).duration_s();
    GaitProgress p;
    p.every = 1;
    std::printf("time_s,percent,muscle,desired_N,delivered_N\n");
    p.report = [&](const KneeModel& model, const SimTK::State& s, const MuscleCmcWindow& w, double) {
        double worst = 0;
        std::string worstName;
        for (int m = 0; m < model.getNumMuscles(); ++m) {
            const double want = w.desiredForce_N[m], got = model.muscle(m).getTendonForce(s);
            const double gap = std::abs(got - want);
            if (gap > worst) worst = gap, worstName = model.muscle(m).getParams().name;
            if (gap > 20 && gap > 0.05 * std::abs(want))
                std::printf("%.4f,%.1f,%s,%.1f,%.1f\n", s.getTime(), 100 * (s.getTime() - heelStrike_s) / cycle_s,
                            model.muscle(m).getParams().name.c_str(), want, got);
        }
        std::printf("%.4f,%.1f,largest gap %s,%.1f,\n", s.getTime(), 100 * (s.getTime() - heelStrike_s) / cycle_s,
                    worstName.c_str(), worst);
    };
    const GaitKneeResult r = runGaitKnee(st, knee, {}, p);
    return r.outcome.failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // InputError names the file and field
        std::fprintf(stderr, "gait_force_delivery: %s\n", e.what());
        return 2;
    }
}
