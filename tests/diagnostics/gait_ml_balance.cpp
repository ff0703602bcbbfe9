// gait_ml_balance: what pushes the tibia medially in the ACL-deficient gait
// run (the mediolateral slide at 1.38-1.41 s)?
//
// Runs one knee of the gait study as kneesim-gait does (runGaitKnee) and, at
// every window's end, sums the forces on the shank and foot (the tibia and
// every body outboard of it) by source along the tibia's lateral axis z_T
// (N, + = lateral): each contact plane (and, as taper_<plane>, the part of it
// along the plane, the edge band's in-plane force), the ligament bundles (the patellar
// tendon bundles apart), the muscles, gravity, everything else (the ground
// reaction and any study load: "load"), and the shank's and foot's momentum
// rate ("ma", their mass times mass-centre acceleration). Newton: the sources
// sum to ma. Prints CSV: time_s, percent, knee_tz_mm, then the sources.
// With AXIS = x the same along the tibia's anterior axis (+ = anterior).
// A diagnostic, not a study. Usage: gait_ml_balance [STUDY] [KNEE] [CYCLE_FRACTION] [AXIS: z or x]
#include "ShankForceBalance.h"
#include "kneesim/CartilageContact.h"
#include "kneesim/GaitStudy.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ThelenMuscle.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

using namespace kneesim;

namespace {

int run(int argc, char** argv) {
    const std::string studyFile = argc > 1 ? argv[1] : defaultGaitStudyFile();
    const std::string knee = argc > 2 ? argv[2] : "acl_deficient";
    GaitStudy st = loadGaitStudy(studyFile);
    st.cycleFraction = argc > 3 ? std::stod(argv[3]) : 0.4;
    const bool anterior = argc > 4 && std::string(argv[4]) == "x";
    const double heelStrike_s = findStudyGaitCycle(st).start_s, cycle_s = findStudyGaitCycle(st).duration_s();
    bool header = false;
    GaitProgress p;
    p.every = 1;
    p.report = [&](const KneeModel& m, const SimTK::State& end, const MuscleCmcWindow&, double) {
        SimTK::State s = end;  // our copy: realized to Acceleration here
        const SimTK::SimbodyMatterSubsystem& matter = m.matter();
        m.system().realize(s, SimTK::Stage::Acceleration);
        const SimTK::MobilizedBody& tibia = m.body(m.tibiaBodyName());
        std::vector<SimTK::MobilizedBodyIndex> shank;
        for (SimTK::MobilizedBodyIndex b(0); b < matter.getNumBodies(); ++b)
            if (isOutboardOf(matter, b, tibia.getMobilizedBodyIndex())) shank.push_back(b);
        // The tibia's lateral axis (or, with AXIS = x, its anterior axis).
        const SimTK::UnitVec3 z_G = anterior ? tibia.getBodyRotation(s).x() : tibia.getBodyRotation(s).z();
        const LigamentSet& lig = *m.ligaments();
        std::vector<bool> isTendon(lig.getNumBundles(), false);
        for (const std::string& n : m.patellarTendonBundles())
            if (int i = lig.findBundle(n); i >= 0) isTendon[i] = true;
        std::map<int, std::string> source;
        source[lig.getForceIndex()] = "ligament";
        if (m.contact()) source[m.contact()->getForceIndex()] = "contact";
        for (int i = 0; i < m.getNumMuscles(); ++i) source[m.muscle(i).getForceIndex()] = "muscles";

        std::vector<std::pair<std::string, double>> f;
        std::vector<size_t> breakdown;  // entries of f that are parts of another, not sources
        auto add = [&](const std::string& k, double v) {
            for (auto& kv : f)
                if (kv.first == k) return void(kv.second += v);
            f.emplace_back(k, v);
        };
        if (m.contact())
            for (int pl = 0; pl < m.contact()->getNumPlanes(); ++pl) {
                // The plane's total, and the part of it that is not along its normal:
                // the edge band's in-plane taper force (CartilageContact.h).
                const CartilageContact& c = *m.contact();
                const double total = ~z_G * c.getForceOnPlaneBody(s, pl)[1];
                const SimTK::Vec3 n_G = tibia.getBodyRotation(s) * SimTK::Vec3(c.getPlane(pl).normal_T);
                const double normal = -c.getNormalForce(s, pl) * (~z_G * n_G);  // on the tibia: -F n
                add("contact_" + c.getPlane(pl).name, total);
                add("taper_" + c.getPlane(pl).name, 0);  // a breakdown, not a source: not summed
                f.back().second = total - normal;
                breakdown.push_back(f.size() - 1);
            }
        double pt = 0, ligOther = 0;
        for (int i = 0; i < lig.getNumBundles(); ++i) {
            double sum = 0;
            for (SimTK::MobilizedBodyIndex b : shank) sum += ~z_G * lig.getBodyForce(s, i, b)[1];
            (isTendon[i] ? pt : ligOther) += sum;
        }
        add("patellar_tendon", pt);
        add("other_ligaments", ligOther);
        // KneeModel offers the force subsystem only non-const; nothing is changed through it.
        const SimTK::GeneralForceSubsystem& forces = const_cast<KneeModel&>(m).forces();
        SimTK::Vector_<SimTK::SpatialVec> bf(matter.getNumBodies());
        SimTK::Vector_<SimTK::Vec3> pf(0);
        SimTK::Vector mf(s.getNU());
        double muscles = 0, gravity = 0, load = 0;
        for (int fi = 0; fi < forces.getNumForces(); ++fi) {
            const SimTK::Force& force = forces.getForce(SimTK::ForceIndex(fi));
            const std::string src = source.count(fi) ? source[fi] : "";
            if (src == "ligament" || src == "contact") continue;  // per bundle / plane above
            bf.setToZero();
            mf.setToZero();
            force.calcForceContribution(s, bf, pf, mf);
            double sum = 0;
            for (SimTK::MobilizedBodyIndex b : shank) sum += ~z_G * bf[b][1];
            if (src == "muscles")
                muscles += sum;
            else if (SimTK::Force::Gravity::isInstanceOf(force) || SimTK::Force::UniformGravity::isInstanceOf(force))
                gravity += sum;
            else
                load += sum;
        }
        add("muscles", muscles);
        add("gravity", gravity);
        add("load_grf", load);
        double ma = 0;
        for (SimTK::MobilizedBodyIndex b : shank) {
            const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
            ma += mb.getBodyMass(s) * (~z_G * mb.findStationAccelerationInGround(s, mb.getBodyMassCenterStation(s)));
        }
        double total = 0;
        for (size_t i = 0; i < f.size(); ++i)
            if (std::find(breakdown.begin(), breakdown.end(), i) == breakdown.end()) total += f[i].second;
        if (!header) {
            std::printf(anterior ? "time_s,percent,knee_tx_mm" : "time_s,percent,knee_tz_mm");
            for (auto& kv : f) std::printf(",%s", kv.first.c_str());
            std::printf(",sum,ma\n");
            header = true;
        }
        std::printf("%.4f,%.1f,%.2f", s.getTime(), 100 * (s.getTime() - heelStrike_s) / cycle_s,
                    1000 * m.coordinateValue(s, m.findCoordinate(anterior ? "knee_tx" : "knee_tz")));
        for (auto& kv : f) std::printf(",%.1f", kv.second);
        std::printf(",%.1f,%.1f\n", total, ma);
    };
    const GaitKneeResult r = runGaitKnee(st, knee, {}, p);
    return r.outcome.failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {  // InputError names the file and field
        std::fprintf(stderr, "gait_ml_balance: %s\n", e.what());
        return 2;
    }
}
