#include "kneesim/LoadingAnalysis.h"

#include "kneesim/InputError.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/MomentArmAboutAxis.h"
#include "kneesim/ThelenMuscle.h"
#include "kneesim/ZeroLagButterworth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kneesim {

LoadingSample sampleLoadingState(const SimTK::State& s) {
    LoadingSample x;
    x.time_s = s.getTime();
    x.q.assign(&s.getQ()[0], &s.getQ()[0] + s.getNQ());
    x.u.assign(&s.getU()[0], &s.getU()[0] + s.getNU());
    if (s.getNZ() > 0) x.z.assign(&s.getZ()[0], &s.getZ()[0] + s.getNZ());
    return x;
}

namespace {

const double kDeg = 180 / SimTK::Pi;

// Zero-lag filter of one column over every sample (uniform spacing assumed: one per window).
std::vector<std::vector<double>> filterColumns(const std::vector<LoadingSample>& samples, bool speeds, double fs,
                                               const LoadingAnalysisOptions& o) {
    const size_t n = samples.size(), m = speeds ? samples[0].u.size() : samples[0].q.size();
    std::vector<std::vector<double>> out(m);
    std::vector<double> col(n);
    for (size_t j = 0; j < m; ++j) {
        for (size_t i = 0; i < n; ++i) col[i] = speeds ? samples[i].u[j] : samples[i].q[j];
        out[j] = lowPassZeroLag(col, fs, o.lowPass_Hz, o.filterOrder);
    }
    return out;
}

// The patellar tendon's line of action in the femur frame from its bundles'
// tensions (state realized to Velocity).
LineOfAction tendonLine(const KneeModel& model, const SimTK::State& s, const std::vector<int>& bundles) {
    const LigamentSet& lig = *model.ligaments();
    const SimTK::MobilizedBody& femur = model.body(model.femurBodyName());
    const SimTK::MobilizedBodyIndex tibia = model.body(model.tibiaBodyName()).getMobilizedBodyIndex();
    const SimTK::Transform X_GF = femur.getBodyTransform(s);
    std::vector<BundleForce> forces;
    for (int i : bundles) {
        // Force on the tibia at its attachment, towards the other end.
        const bool insertionOnTibia = lig.getBundle(i).insertionBody == tibia;
        const SimTK::Vec3 pT = insertionOnTibia ? lig.getInsertionInGround(s, i) : lig.getOriginInGround(s, i);
        const SimTK::Vec3 pO = insertionOnTibia ? lig.getOriginInGround(s, i) : lig.getInsertionInGround(s, i);
        const SimTK::Vec3 d = pO - pT;
        const double len = d.norm();
        if (!(len > 0)) continue;
        forces.push_back({~X_GF * pT, ~X_GF.R() * (lig.getTension(s, i) / len * d)});
    }
    if (forces.empty()) return {};
    return lineOfActionFromBundles(forces);
}

double bandMean(const std::vector<double>& x, const std::vector<double>& flex, const double band[2], int& count) {
    double sum = 0;
    count = 0;
    for (size_t i = 0; i < x.size(); ++i)
        if (flex[i] >= band[0] && flex[i] <= band[1]) sum += x[i], ++count;
    return count ? sum / count : std::numeric_limits<double>::quiet_NaN();
}

PostureMeans postureMeans(const LoadingAnalysis& a, const double band[2]) {
    PostureMeans p;
    p.anterior_m = bandMean(a.anterior_m, a.flexion_deg, band, p.samples);
    p.internalRotation_deg = bandMean(a.internalRotation_deg, a.flexion_deg, band, p.samples);
    p.superiorPatella_m = bandMean(a.superiorPatella_m, a.flexion_deg, band, p.samples);
    return p;
}

}  // namespace

LoadingAnalysis analyseLoading(const KneeModel& model, const SimTK::State& templateState,
                               const std::vector<LoadingSample>& samples, const LoadingAnalysisOptions& o,
                               const std::string& event, const std::string& origin) {
    LoadingAnalysis a;
    if (event != "extension" && event != "flexion")
        throw InputError(origin, "quadriceps_event", "expected extension or flexion, got '" + event + "'");
    const KneeModel::Coordinate& cFlex = model.findCoordinate(o.flexionCoordinate);
    const KneeModel::Coordinate& cAnt = model.findCoordinate(o.anteriorCoordinate);
    const KneeModel::Coordinate& cRot = model.findCoordinate(o.internalRotationCoordinate);
    const KneeModel::Coordinate& cPat = model.findCoordinate(o.superiorPatellaCoordinate);
    std::vector<int> quadriceps;
    for (const std::string& name : o.quadriceps) {
        const int i = model.findMuscle(name);
        if (i < 0) throw InputError(origin, "quadriceps", "'" + name + "' is not a muscle of " + model.spec().name);
        quadriceps.push_back(i);
    }
    if (samples.size() < 2 || samples.back().time_s < o.from_s) return a;
    const double dt = (samples.back().time_s - samples.front().time_s) / double(samples.size() - 1);
    const auto q = filterColumns(samples, false, 1 / dt, o), u = filterColumns(samples, true, 1 / dt, o);

    std::vector<int> tendon;
    if (model.ligaments())
        for (const std::string& b : model.patellarTendonBundles())
            if (const int i = model.ligaments()->findBundle(b); i >= 0) tendon.push_back(i);
    const SimTK::MobilizedBody& femur = model.body(model.femurBodyName());
    const SimTK::MobilizedBody& tibia = model.body(model.tibiaBodyName());

    SimTK::State s = templateState;
    std::vector<SimTK::Transform> X_FT;
    std::vector<double> flex_rad;
    std::vector<LineOfAction> lines;
    for (size_t i = 0; i < samples.size(); ++i) {
        if (samples[i].time_s < o.from_s - 1e-9) continue;
        s.setTime(samples[i].time_s);
        for (size_t j = 0; j < q.size(); ++j) s.updQ()[SimTK::QIndex(int(j))] = q[j][i];
        for (size_t j = 0; j < u.size(); ++j) s.updU()[SimTK::UIndex(int(j))] = u[j][i];
        for (size_t j = 0; j < samples[i].z.size() && j < size_t(s.getNZ()); ++j)
            s.updZ()[SimTK::ZIndex(int(j))] = samples[i].z[j];
        model.system().realize(s, SimTK::Stage::Velocity);
        const double flex = model.coordinateValue(s, cFlex);
        a.time_s.push_back(samples[i].time_s);
        a.flexion_deg.push_back(flex * kDeg);
        a.anterior_m.push_back(model.coordinateValue(s, cAnt));
        a.internalRotation_deg.push_back(model.coordinateValue(s, cRot) * kDeg);
        a.superiorPatella_m.push_back(model.coordinateValue(s, cPat));
        double act = 0;  // unfiltered: the seed plots activations as computed
        for (int m : quadriceps) act += model.muscle(m).getActivation(s);
        a.quadriceps.push_back(quadriceps.empty() ? 0.0 : act / double(quadriceps.size()));
        X_FT.push_back(~femur.getBodyTransform(s) * tibia.getBodyTransform(s));
        flex_rad.push_back(flex);
        lines.push_back(tendon.empty() ? LineOfAction{} : tendonLine(model, s, tendon));
    }
    if (a.time_s.empty()) return a;
    a.analysed = true;

    // FHA per step; the reference point (nearest axis point) is the knee: the
    // tibia origin at the first analysed sample.
    const SimTK::Vec3 knee_F = X_FT.front().p();
    for (const AngleStepAxis& st : helicalAxesAlongAngle(X_FT, flex_rad, o.helicalStep_deg / kDeg, knee_F)) {
        LoadingHelicalStep h;
        h.step = st;
        // The tendon line where flexion crosses the step's middle level (the
        // moment arm is reported against flexion), between the two samples around it.
        const double midLevel = 0.5 * (st.fromAngle_rad + st.toAngle_rad);
        h.midFlexion_deg = midLevel * kDeg;
        size_t i0 = std::min(size_t(0.5 * (st.fromSample + st.toSample)), flex_rad.size() - 1);
        double f = 0;
        for (size_t i = size_t(st.fromSample); i + 1 < flex_rad.size() && double(i) <= st.toSample; ++i)
            if ((flex_rad[i] - midLevel) * (flex_rad[i + 1] - midLevel) <= 0 && flex_rad[i] != flex_rad[i + 1]) {
                i0 = i;
                f = (midLevel - flex_rad[i]) / (flex_rad[i + 1] - flex_rad[i]);
                break;
            }
        const size_t i1 = std::min(i0 + 1, a.time_s.size() - 1);
        h.midTime_s = (1 - f) * a.time_s[i0] + f * a.time_s[i1];
        h.hasIntersection = intersectWithPlane(st.axis, SimTK::Vec3(0), SimTK::Vec3(0, 0, 1), h.intersection_m);
        h.ptMomentArm_m = std::numeric_limits<double>::quiet_NaN();
        const LineOfAction& l0 = lines[i0];
        const LineOfAction& l1 = lines[i1];
        if (st.axis.defined && l0.defined && l1.defined) {
            const SimTK::Vec3 p = (1 - f) * l0.point_m + f * l1.point_m;
            const SimTK::Vec3 d = (1 - f) * l0.direction + f * l1.direction;
            h.ptMomentArm_m = momentArm(st.axis.point_m, st.axis.direction, p, d);  // Eq 8
        }
        a.axes.push_back(h);
    }

    a.extended = postureMeans(a, o.extendedBand_deg);
    a.flexed = postureMeans(a, o.flexedBand_deg);

    // Quadriceps peak (in the analysed span) and the nearest chosen flexion
    // extreme of the whole filtered record: a local extremum inside it, or an
    // end of the record that is a one-sided extremum within a tenth of the
    // record's flexion range of its extreme value (the task ends at peak
    // extension, which has no later sample; CMC's tracking error there is ~1 deg).
    const size_t peak = size_t(std::max_element(a.quadriceps.begin(), a.quadriceps.end()) - a.quadriceps.begin());
    a.quadricepsPeak_s = a.time_s[peak];
    a.quadricepsPeak = a.quadriceps[peak];
    const double sign = event == "flexion" ? 1.0 : -1.0;
    const SimTK::QIndex qFlex = model.qIndex(templateState, cFlex);
    std::vector<double> x(samples.size());  // sign * flexion (deg): the chosen extreme is a maximum of x
    for (size_t i = 0; i < x.size(); ++i) x[i] = sign * cFlex.sign * q[qFlex][i] * kDeg;
    const double xMax = *std::max_element(x.begin(), x.end()), xMin = *std::min_element(x.begin(), x.end());
    const double nearEnough = 0.1 * (xMax - xMin);  // an end within a tenth of the range of the extreme
    double best = std::numeric_limits<double>::infinity();
    a.quadricepsEvent_s = std::numeric_limits<double>::quiet_NaN();
    for (size_t i = 0; i < x.size(); ++i) {
        const bool first = i == 0, last = i + 1 == x.size();
        const bool extreme = first  ? x.size() > 1 && x[0] >= x[1] && x[0] >= xMax - nearEnough
                             : last ? x[i] >= x[i - 1] && x[i] >= xMax - nearEnough
                                    : x[i] >= x[i - 1] && x[i] > x[i + 1];
        if (extreme && std::abs(samples[i].time_s - a.quadricepsPeak_s) < best) {
            best = std::abs(samples[i].time_s - a.quadricepsPeak_s);
            a.quadricepsEvent_s = samples[i].time_s;
        }
    }
    a.quadricepsLead_s = a.quadricepsPeak_s - a.quadricepsEvent_s;
    return a;
}

}  // namespace kneesim
