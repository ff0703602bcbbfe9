// Knee and ankle moment arms of every muscle of the lower-limb model that
// crosses the knee or the ankle, each against a published band.
//
// Moment arm by tendon excursion (the seed's Eq 2, r = -dL/dtheta; Spoor et
// al. 1990 and Buford et al. 1997 measured it the same way on cadavers):
//  * knee: flexion moment arm r = -dL/d(flexion), positive for a flexor, at
//    every 5 deg from 0 to 90 deg, the ankle at 0. The knee flexes about the
//    tibia origin with the secondary coordinates at zero; the patella follows
//    its path so that the patellar tendon (patlig) keeps its full-extension
//    length (a near-inextensible tendon). The vastii and rectus femoris insert
//    on the patella, so their arm is the quadriceps tendon's excursion through
//    the patella per radian of knee flexion (what Visser et al. 1990 and Buford
//    et al. 1997 measured for the quadriceps);
//  * ankle: plantarflexion moment arm r = dL/d(dorsiflexion), positive for a
//    plantarflexor, at every 5 deg from -30 (plantarflexed) to +30 deg
//    (dorsiflexed) about the ankle (talocrural) pin, the knee extended,
//    subtalar and metatarsophalangeal joints at 0.
// Central differences of +-0.25 deg (the length is smooth; the truncation
// error is far below 0.1 mm).
//
// Bands (mm): the published range of each muscle or group, from the sources
// named per row. Where a source gives a range over the joint's motion, the
// band is that range; where two sources disagree the band spans both.
// Every muscle whose path spans the knee or the ankle must have a row (a test
// below derives the list from the path's bodies: no muscle is left out).
// Where the model is outside a band today the angles are listed, with the
// cause, in kOutsideBand; the band tests hold that list exact both ways.
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ThelenMuscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

using namespace kneesim;

namespace {

const double kDeg = SimTK::Pi / 180;

struct Band {
    const char* muscle;
    double lo_mm, hi_mm;  ///< signed (knee: + flexes; ankle: + plantarflexes)
    const char* source;
};

// Knee flexion moment arm, 0-90 deg (+ flexor, - extensor).
const Band kKneeBands[] = {
    // Hamstrings. Spoor & van Leeuwen 1992 (J Biomech 25:201, tendon travel):
    // semitendinosus 40-55, semimembranosus 20-40, biceps femoris ~20 mm;
    // Buford et al. 1997 (IEEE Trans Rehabil Eng 5:367, 15 cadaver knees,
    // 0-120 deg) and Herzog & Read 1993 (J Anat 182:213): hamstring arms rise
    // from 10-30 mm near extension to 30-60 mm at 60-90 deg.
    {"semitendinosus", 10, 60, "Spoor & van Leeuwen 1992; Buford et al. 1997; Herzog & Read 1993"},
    {"semimembranosus", 10, 50, "Spoor & van Leeuwen 1992; Buford et al. 1997; Herzog & Read 1993"},
    {"biceps_femoris_long_head", 10, 45, "Spoor & van Leeuwen 1992; Buford et al. 1997; Visser et al. 1990"},
    {"biceps_femoris_short_head", 10, 45, "Buford et al. 1997 (biceps femoris short head)"},
    // Gracilis and sartorius: small near extension, rising with flexion
    // (Spoor & van Leeuwen 1992; Buford et al. 1997): 5-45 mm over 0-90 deg.
    {"gracilis", 5, 45, "Spoor & van Leeuwen 1992; Buford et al. 1997"},
    {"sartorius", 5, 45, "Spoor & van Leeuwen 1992; Buford et al. 1997"},
    // Gastrocnemii: 12-20 mm (Spoor & van Leeuwen 1992; Spoor et al. 1990,
    // J Biomech 23:1247), 10-30 mm over 0-90 deg (Buford et al. 1997), which
    // Arnold et al. 2010's model (Ann Biomed Eng 38:269) reproduces.
    {"gastrocnemius_lateral_head", 10, 30, "Spoor et al. 1990; Spoor & van Leeuwen 1992; Buford et al. 1997"},
    {"gastrocnemius_medial_head", 10, 30, "Spoor et al. 1990; Spoor & van Leeuwen 1992; Buford et al. 1997"},
    // Tensor fasciae latae via the iliotibial tract: a weak extensor near
    // extension that turns flexor with flexion (Buford et al. 1997; Spoor &
    // van Leeuwen 1992 call its tendon-travel arm unreliable): +-20 mm.
    {"tensor_fascia_latae", -20, 20, "Buford et al. 1997; Spoor & van Leeuwen 1992"},
    // Quadriceps through the patella (tendon excursion per knee rotation):
    // 35-55 mm over 0-90 deg (Visser et al. 1990, Eur J Appl Physiol 61:453;
    // Buford et al. 1997), rectus femoris 20-40 mm (Spoor & van Leeuwen 1992).
    {"rectus_femoris", -55, -20, "Spoor & van Leeuwen 1992; Visser et al. 1990; Buford et al. 1997"},
    {"vastus_intermedius", -55, -20, "Visser et al. 1990; Buford et al. 1997"},
    {"vastus_lateralis", -55, -20, "Visser et al. 1990; Buford et al. 1997"},
    {"vastus_medialis", -55, -20, "Visser et al. 1990; Buford et al. 1997"},
};

// Ankle plantarflexion moment arm, -30 to +30 deg (+ plantarflexor).
const Band kAnkleBands[] = {
    // Achilles tendon: 35-55 mm in cadavers over the range (Spoor et al.
    // 1990; Klein et al. 1996, J Biomech 29:21), 34.6-36.9 mm in vivo at rest
    // (Manal et al. 2013, Physiol Rep 1:e00139), up to ~60 mm in vivo in
    // plantarflexion (Maganaris et al. 1998): 30-60 mm.
    {"soleus", 30, 60, "Spoor et al. 1990; Klein et al. 1996; Manal et al. 2013"},
    {"gastrocnemius_lateral_head", 30, 60, "Spoor et al. 1990; Klein et al. 1996; Manal et al. 2013"},
    {"gastrocnemius_medial_head", 30, 60, "Spoor et al. 1990; Klein et al. 1996; Manal et al. 2013"},
    // Dorsiflexors: tibialis anterior 29-45 mm in vivo (Maganaris et al.
    // 2000, J Biomech 33:375), 25-45 mm in cadavers (Spoor et al. 1990; Klein
    // et al. 1996); the long toe extensors and peroneus tertius a little less
    // (Spoor et al. 1990; Klein et al. 1996): 15-45 mm.
    {"tibialis_anterior", -50, -20, "Maganaris et al. 2000; Spoor et al. 1990; Klein et al. 1996"},
    {"extensor_digitorum_longus", -45, -15, "Spoor et al. 1990; Klein et al. 1996"},
    {"extensor_hallucis_longus", -45, -15, "Spoor et al. 1990; Klein et al. 1996"},
    {"peroneus_tertius", -45, -10, "Spoor et al. 1990"},
    // Deep flexors and peronei: small plantarflexion arms, 5-25 mm,
    // increasing toward plantarflexion (Spoor et al. 1990; Klein et al. 1996).
    {"tibialis_posterior", 3, 30, "Spoor et al. 1990; Klein et al. 1996"},
    {"flexor_digitorum_longus", 3, 30, "Spoor et al. 1990; Klein et al. 1996"},
    {"flexor_hallucis_longus", 3, 30, "Spoor et al. 1990; Klein et al. 1996"},
    {"peroneus_longus", 3, 30, "Spoor et al. 1990; Klein et al. 1996"},
    {"peroneus_brevis", 3, 30, "Spoor et al. 1990; Klein et al. 1996"},
};

// Where the model is outside its band today, angle by angle: each entry names
// the cause and what would move it. The band tests check both ways: every
// value outside a band is listed here, and every listed value is outside (so
// a fix shows up as a failure that asks for the entry to be deleted).
enum class Joint { Knee, Ankle };
struct OutsideBand {
    const char* muscle;
    Joint joint;
    int fromDeg, toDeg;  ///< inclusive, on the test's 5 deg grid
    const char* why;
};
const OutsideBand kOutsideBand[] = {
    // Hamstrings and gracilis: Table 25's straight paths from the pelvis to
    // tibial insertions 51-67 mm (sagittal distance) from the tibia origin,
    // about which the knee flexes here. In flexion the line stays near the
    // thigh's axis while the insertion swings round, so the arm peaks at that
    // distance (51, 53, 52, 67, 51 mm for semimembranosus, biceps long and
    // short heads, semitendinosus, gracilis) when the tendon is perpendicular
    // to the radius, at 45-75 deg. Moving it needs digitised insertions (e.g.
    // Arnold et al. 2010's) or condyle wraps fitted to Buford et al. 1997's
    // curves, and a flexion axis through the epicondyles: not done.
    {"semitendinosus", Joint::Knee, 40, 90, "Table 25 insertion geometry (straight path)"},
    {"semimembranosus", Joint::Knee, 50, 65, "Table 25 insertion geometry (straight path)"},
    {"biceps_femoris_long_head", Joint::Knee, 25, 80, "Table 25 insertion geometry (straight path)"},
    {"biceps_femoris_short_head", Joint::Knee, 45, 90, "Table 25 insertion geometry (straight path)"},
    {"gracilis", Joint::Knee, 50, 90, "Table 25 insertion geometry (its ellipsoid wrap never engages)"},
    // At 25-30 deg of dorsiflexion, beyond the range the in vivo studies
    // measured (Manal et al. 2013: -20 to +20 deg): the Achilles tendon's and
    // the flexor digitorum longus' lines pass close to the ankle axis there.
    {"soleus", Joint::Ankle, 30, 30, "Table 25 calcaneal insertion; beyond the measured range"},
    {"flexor_digitorum_longus", Joint::Ankle, 30, 30, "Table 25 retromalleolar point; beyond the measured range"},
};

bool listedOutside(const char* muscle, Joint joint, int deg) {
    for (const OutsideBand& o : kOutsideBand)
        if (o.joint == joint && std::string(o.muscle) == muscle && o.fromDeg <= deg && deg <= o.toDeg) return true;
    return false;
}

/// Checks one value against its band and the outside-band list.
void expectBand(const Band& b, Joint joint, int deg, double r_mm) {
    const bool inBand = b.lo_mm <= r_mm && r_mm <= b.hi_mm;
    const bool listed = listedOutside(b.muscle, joint, deg);
    const char* where = joint == Joint::Knee ? " deg flexion: " : " deg dorsiflexion: ";
    EXPECT_TRUE(inBand || listed) << b.muscle << " at " << deg << where << r_mm << " mm outside the band " << b.lo_mm
                                  << " to " << b.hi_mm << " mm (" << b.source << ")";
    EXPECT_FALSE(inBand && listed) << b.muscle << " at " << deg << where << r_mm
                                   << " mm is now inside its band: delete it from kOutsideBand";
}

struct Limb {
    KneeModel model{loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml")};
    SimTK::State s = model.system().getDefaultState();
    int pt = model.ligaments()->findBundle("patlig");
    double ptLength0 = 0;
    SimTK::QIndex ankleQ;
    Limb() {
        model.system().realize(s, SimTK::Stage::Position);
        ptLength0 = model.ligaments()->getLength(s, pt);
        ankleQ = model.qIndex(s, model.findCoordinate("ankle_angle"));
    }
    /// Flex the knee; put the patella where the patellar tendon has its
    /// full-extension length (bisection on the patella coordinate).
    void setFlexion(double theta) {
        s.updQ()[model.extensionQ(s)] = -theta;
        const SimTK::QIndex qp = model.patellofemoral().getFirstQIndex(s);
        double lo = -0.08, hi = 0.02;  // patella displacement from extension (m)
        for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            s.updQ()[qp] = mid;
            model.system().realize(s, SimTK::Stage::Position);
            (model.ligaments()->getLength(s, pt) > ptLength0 ? hi : lo) = mid;  // lower patella = shorter tendon
        }
        s.updQ()[qp] = 0.5 * (lo + hi);
        model.system().realize(s, SimTK::Stage::Position);
    }
    /// Flex the knee leaving the patella where it is (for paths that do not
    /// touch it).
    void setFlexionOnly(double theta) {
        s.updQ()[model.extensionQ(s)] = -theta;
        model.system().realize(s, SimTK::Stage::Position);
    }
    void setDorsiflexion(double angle) {
        s.updQ()[ankleQ] = angle;  // ankle_angle: + dorsiflexion (sign +1)
        model.system().realize(s, SimTK::Stage::Position);
    }
    double length(int m) const { return model.muscle(m).getPathLength(s); }
    /// Ankle plantarflexion moment arm dL/d(dorsiflexion) (m), central difference.
    double ankleArm(int m, double angle, double h = 0.25 * kDeg) {
        setDorsiflexion(angle + h);
        const double Lp = length(m);
        setDorsiflexion(angle - h);
        const double Lm = length(m);
        return (Lp - Lm) / (2 * h);
    }
};

Limb& limb() {
    static Limb l;  // one model for the suite (building it takes ~0.1 s)
    return l;
}

/// Does the muscle's path have points on both sides of a joint (proximal set
/// of bodies vs the rest)?
bool spans(const KneeModel& model, int m, const std::set<std::string>& proximal) {
    std::set<int> prox;
    for (const auto& b : proximal) prox.insert(int(model.body(b).getMobilizedBodyIndex()));
    bool hasProx = false, hasDist = false;
    for (const auto& p : model.muscle(m).getPath().getPoints()) (prox.count(int(p.body)) ? hasProx : hasDist) = true;
    return hasProx && hasDist;
}

void printRow(const Band& b, const std::vector<double>& arm_mm) {
    std::printf("%-27s", b.muscle);
    for (double r : arm_mm) std::printf(" %5.1f", r);
    std::printf("  [%g, %g]\n", b.lo_mm, b.hi_mm);
    std::fflush(stdout);
}

template <size_t N>
std::set<std::string> names(const Band (&bands)[N]) {
    std::set<std::string> out;
    for (const Band& b : bands) out.insert(b.muscle);
    return out;
}

}  // namespace

TEST(MuscleMomentArmTable, EveryMuscleCrossingTheKneeOrAnkleHasABand) {
    const KneeModel& model = limb().model;
    // The patella counts as distal to the knee: the quadriceps reach the tibia
    // through it and the patellar tendon.
    const std::set<std::string> aboveKnee{"pelvis", "femur"};
    const std::set<std::string> aboveAnkle{"pelvis", "femur", "patella", "tibia"};
    const std::set<std::string> knee = names(kKneeBands), ankle = names(kAnkleBands);
    int nKnee = 0, nAnkle = 0;
    for (int m = 0; m < model.getNumMuscles(); ++m) {
        const std::string& n = model.muscle(m).getParams().name;
        const bool k = spans(model, m, aboveKnee), a = spans(model, m, aboveAnkle);
        EXPECT_EQ(k, knee.count(n) == 1) << n
                                         << (k ? " crosses the knee but has no band"
                                               : " has a knee band but does not cross it");
        EXPECT_EQ(a, ankle.count(n) == 1)
            << n << (a ? " crosses the ankle but has no band" : " has an ankle band but does not cross it");
        nKnee += k;
        nAnkle += a;
    }
    // The 44-muscle model: 13 muscles cross the knee, 12 the ankle (the two
    // gastrocnemii both).
    EXPECT_EQ(nKnee, 13);
    EXPECT_EQ(nAnkle, 12);
}

TEST(MuscleMomentArmTable, KneeFlexionMomentArmsInPublishedBandsAt0To90Deg) {
    Limb& L = limb();
    L.setDorsiflexion(0);
    std::printf("knee flexion moment arm (mm, + flexes) at 0, 5, ..., 90 deg; band\n");
    // Lengths of every muscle at each flexion +- h (one patella placement per
    // knee angle serves all muscles).
    const int nBands = int(sizeof(kKneeBands) / sizeof(kKneeBands[0]));
    std::vector<int> muscle(nBands);
    for (int k = 0; k < nBands; ++k) {
        muscle[k] = L.model.findMuscle(kKneeBands[k].muscle);
        ASSERT_GE(muscle[k], 0) << kKneeBands[k].muscle;
    }
    const double h = 0.25 * kDeg;
    std::vector<std::vector<double>> armOf(nBands);
    for (int deg = 0; deg <= 90; deg += 5) {
        std::vector<double> Lp(nBands);
        L.setFlexion(deg * kDeg + h);
        for (int k = 0; k < nBands; ++k) Lp[k] = L.length(muscle[k]);
        L.setFlexion(deg * kDeg - h);
        for (int k = 0; k < nBands; ++k) armOf[k].push_back(-1000 * (Lp[k] - L.length(muscle[k])) / (2 * h));
    }
    for (int k = 0; k < nBands; ++k) {
        const Band& b = kKneeBands[k];
        const std::vector<double>& arm_mm = armOf[k];
        printRow(b, arm_mm);
        for (int i = 0, deg = 0; deg <= 90; ++i, deg += 5) {
            expectBand(b, Joint::Knee, deg, arm_mm[i]);
        }
    }
    L.setFlexion(0);
}

TEST(MuscleMomentArmTable, AnklePlantarflexionMomentArmsInPublishedBandsAtMinus30To30Deg) {
    Limb& L = limb();
    L.setFlexion(0);
    std::printf("ankle plantarflexion moment arm (mm, + plantarflexes) at -30, -25, ..., 30 deg dorsiflexion; band\n");
    for (const Band& b : kAnkleBands) {
        const int m = L.model.findMuscle(b.muscle);
        ASSERT_GE(m, 0) << b.muscle;
        std::vector<double> arm_mm;
        for (int deg = -30; deg <= 30; deg += 5) arm_mm.push_back(1000 * L.ankleArm(m, deg * kDeg));
        printRow(b, arm_mm);
        for (int i = 0, deg = -30; deg <= 30; ++i, deg += 5) {
            expectBand(b, Joint::Ankle, deg, arm_mm[i]);
        }
    }
    L.setDorsiflexion(0);
}

// The gastrocnemius path over its condyle cylinder (femur to calcaneus: the
// patella plays no part): the moment arm from the
// analytic path derivative (the lengthening speed at a unit knee flexion
// speed, MusclePath's gradient) equals -dL/dtheta from the lengths, and the
// length has no kink (the arm moves little between neighbouring 0.25 deg
// samples, also where the wrap engages and lets go).
TEST(MuscleMomentArmTable, GastrocnemiusPathIsSmoothAndItsSpeedMatchesTheLengthDerivative) {
    Limb& L = limb();
    L.setDorsiflexion(0);
    const KneeModel::Coordinate& flexion = L.model.findCoordinate("knee_flexion");
    const SimTK::UIndex uFlex = L.model.uIndex(L.s, flexion);
    for (const char* name : {"gastrocnemius_lateral_head", "gastrocnemius_medial_head"}) {
        const int m = L.model.findMuscle(name);
        ASSERT_GE(m, 0);
        double prevArm = NAN, maxStep_mm = 0;
        for (double deg = 0; deg <= 90.0 + 1e-9; deg += 0.25) {
            const double th = deg * kDeg;
            const double h = 0.01 * kDeg;
            L.setFlexionOnly(th + h);
            const double Lp = L.length(m);
            L.setFlexionOnly(th - h);
            const double armFd = -(Lp - L.length(m)) / (2 * h);
            L.setFlexionOnly(th);
            L.s.updU() = 0;
            L.s.updU()[uFlex] = flexion.sign;  // unit flexion speed (the coordinate's speed = sign * u)
            L.model.system().realize(L.s, SimTK::Stage::Velocity);
            const double armAnalytic = -L.model.muscle(m).getLengtheningSpeed(L.s);
            EXPECT_NEAR(armAnalytic, armFd, 1e-6) << name << " at " << deg << " deg";
            if (!std::isnan(prevArm)) maxStep_mm = std::max(maxStep_mm, 1000 * std::abs(armFd - prevArm));
            prevArm = armFd;
        }
        L.s.updU() = 0;
        std::printf("%s: largest moment-arm change between 0.25 deg samples %.3f mm\n", name, maxStep_mm);
        // A jump in dL/dtheta (a wrap flipping sides or letting go with a
        // finite arc) would change the arm by millimetres in one sample.
        EXPECT_LT(maxStep_mm, 0.5) << name;
    }
    L.setFlexion(0);
}
