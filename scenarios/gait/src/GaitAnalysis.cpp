#include "kneesim/GaitAnalysis.h"

#include "kneesim/InputError.h"
#include "kneesim/HelicalAxesAlongAngle.h"
#include "kneesim/KneeModel.h"
#include "kneesim/ModelFile.h"
#include "kneesim/MomentArmAboutAxis.h"
#include "kneesim/StatesReplay.h"
#include "kneesim/StoTable.h"
#include "kneesim/ZeroLagButterworth.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

namespace kneesim {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double jsonNumber(const nlohmann::json& js, const std::string& key, const std::string& path) {
    if (!js.contains(key)) throw InputError(path, key, "missing field (a number)");
    if (!js[key].is_number()) throw InputError(path, key, "expected a number");
    const double v = js[key].get<double>();
    if (!std::isfinite(v)) throw InputError(path, key, "expected a finite number");
    return v;
}

// A table of the knee's folder (one recorder with states.sto).
StoTable readCompanion(const fs::path& folder, const std::string& file) {
    const std::string path = (folder / file).string();
    if (!fs::exists(path)) throw InputError(path, "", "missing (every knee folder holds CmcRecorder's tables)");
    StoTable t = readStoFile(path, NonFiniteValues::Keep);
    for (int r = 1; r < t.numRows(); ++r)
        if (!(t.time(r) > t.time(r - 1)))
            throw InputError(path, "time, row " + std::to_string(r + 1), "time does not increase");
    return t;
}

// A column at states.sto's times. Tables written at the window's end (muscle
// forces, contact) share them; tables written at its start (excitations: the
// controls held over the window) are read as that hold: at a window's end
// time, the row of the window that ended there, i.e. the last row before it.
std::vector<double> columnAtStates(const StoTable& t, const std::string& label, const std::string& path,
                                   const std::vector<double>& time) {
    const auto& l = t.labels();
    if (std::find(l.begin(), l.end(), label) == l.end())
        throw InputError(path, "column '" + label + "'", "missing (named by the gait report file)");
    if (t.numRows() == 0) throw InputError(path, "rows", "no rows");
    const std::vector<double> v = t.column(label);
    bool same = t.numRows() == int(time.size());
    for (int r = 0; same && r < t.numRows(); ++r) same = std::abs(t.time(r) - time[size_t(r)]) <= 1e-9;
    if (same) return v;
    std::vector<double> out(time.size());
    int r = 0;
    for (size_t i = 0; i < time.size(); ++i) {
        while (r + 1 < t.numRows() && t.time(r + 1) < time[i] - 1e-9) ++r;
        out[i] = v[size_t(r)];
    }
    return out;
}

bool hasColumn(const StoTable& t, const std::string& label) {
    return std::find(t.labels().begin(), t.labels().end(), label) != t.labels().end();
}

struct TendonBundle {
    std::string tibiaBody, otherBody;
    SimTK::Vec3 tibiaPoint_m, otherPoint_m;
};

// The tendon bundles' attachments: the model's own, else the geometry model's.
std::vector<TendonBundle> tendonBundles(const KneeModel& model, const GaitAnalysisOptions& o,
                                        std::vector<std::string>& warnings) {
    const ModelSpec* spec = &model.spec();
    std::vector<std::string> names = model.patellarTendonBundles();
    std::unique_ptr<ModelSpec> geometry;
    const bool own = !names.empty() && std::all_of(names.begin(), names.end(), [&](const std::string& n) {
        return model.spec().findLigament(n) != nullptr;
    });
    std::string from = model.spec().sourceFile;
    if (!own) {
        if (o.tendonGeometryModel.empty()) {
            warnings.push_back(
                "the model has no patellar tendon bundles and the report names no tendon geometry "
                "model: no PT moment arm");
            return {};
        }
        geometry = std::make_unique<ModelSpec>(loadModelSpec(o.tendonGeometryModel));
        spec = geometry.get();
        from = o.tendonGeometryModel;
        names.clear();
        if (const JointSpec* pf = spec->findJointOfType("patellofemoral_path")) names = pf->patellarTendon;
    }
    std::vector<TendonBundle> out;
    for (const std::string& n : names) {
        const LigamentSpec* l = spec->findLigament(n);
        if (!l) throw InputError(from, "patellar_tendon", "bundle '" + n + "' is not a ligament of the model");
        const bool insertionOnTibia = l->insertion.body == model.tibiaBodyName();
        const BodyPointSpec& t = insertionOnTibia ? l->insertion : l->origin;
        const BodyPointSpec& p = insertionOnTibia ? l->origin : l->insertion;
        for (const std::string& b : {t.body, p.body})
            if (!model.hasBody(b))
                throw InputError(from, "ligament " + n,
                                 "attached to body '" + b + "', which " + model.spec().name + " does not have");
        out.push_back({t.body, p.body, t.point_m, p.point_m});
    }
    return out;
}

// Resultant line of unit forces along the bundles, on the tibia, in the femur frame.
LineOfAction tendonLine(const KneeModel& model, const SimTK::State& s, const std::vector<TendonBundle>& bundles,
                        const SimTK::Transform& X_GF) {
    std::vector<BundleForce> forces;
    for (const TendonBundle& b : bundles) {
        const SimTK::Vec3 pT = model.body(b.tibiaBody).findStationLocationInGround(s, b.tibiaPoint_m);
        const SimTK::Vec3 pO = model.body(b.otherBody).findStationLocationInGround(s, b.otherPoint_m);
        const SimTK::Vec3 d = pO - pT;
        if (!(d.norm() > 0)) continue;
        forces.push_back({~X_GF * pT, ~X_GF.R() * d.normalize()});
    }
    if (forces.empty()) return {};
    return lineOfActionFromBundles(forces);
}

// Fractional position of time t among the samples: index i and fraction f in [0, 1].
bool locate(const std::vector<double>& t, double at, size_t& i, double& f) {
    const double tol = 1e-9;
    if (t.size() < 2 || at < t.front() - tol || at > t.back() + tol) return false;
    i = size_t(std::upper_bound(t.begin(), t.end(), at) - t.begin());
    i = i == 0 ? 0 : std::min(i - 1, t.size() - 2);
    f = std::clamp((at - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0);
    return true;
}

}  // namespace

GaitCycleInfo readGaitCycleJson(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the gait cycle file");
    nlohmann::json js;
    try {
        js = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        throw InputError(path, "", std::string("not JSON: ") + e.what());
    }
    GaitCycleInfo c;
    c.source = path;
    if (!js.contains("foot") || !js["foot"].is_string()) throw InputError(path, "foot", "expected a string");
    c.foot = js["foot"].get<std::string>();
    c.heelStrike_s = jsonNumber(js, "heel_strike_s", path);
    c.toeOff_s = jsonNumber(js, "toe_off_s", path);
    c.nextHeelStrike_s = jsonNumber(js, "next_heel_strike_s", path);
    c.threshold_N = jsonNumber(js, "threshold_N", path);
    c.bodyWeight_N = jsonNumber(js, "body_weight_N", path);
    if (!(c.heelStrike_s < c.toeOff_s && c.toeOff_s < c.nextHeelStrike_s))
        throw InputError(path, "toe_off_s", "expected heel_strike_s < toe_off_s < next_heel_strike_s");
    if (!(c.bodyWeight_N > 0)) throw InputError(path, "body_weight_N", "expected a positive weight (N)");
    return c;
}

const std::vector<double>* GaitKneeAnalysis::find(const std::string& name) const {
    const auto it = series.find(name);
    return it == series.end() ? nullptr : &it->second;
}

GaitKneeAnalysis analyseGaitKnee(const std::string& knee, const std::string& modelFile, const std::string& folderName,
                                 const GaitCycleInfo& cycle, const GaitAnalysisOptions& o) {
    GaitKneeAnalysis a;
    a.knee = knee;
    a.modelFile = modelFile;
    a.folder = folderName;
    a.toeOff_percent = cycle.toeOff_percent();
    const fs::path folder(folderName);
    const std::string statesPath = (folder / "states.sto").string();
    if (!fs::exists(statesPath)) throw InputError(statesPath, "", "missing: the knee's CMC states");
    const StoTable states = readStoFile(statesPath);
    if (states.numRows() < 2) throw InputError(statesPath, "rows", "fewer than 2 rows: nothing to analyse");
    const BodyWeight bw(cycle.bodyWeight_N, cycle.source + ": body_weight_N");

    // The model the run used: its file with the changes its summary records.
    const fs::path summary = folder / "summary.json";
    if (fs::exists(summary)) a.modelChanges = readRecordedModelChanges(summary.string());
    KneeModel model(loadChangedModel(modelFile, nullptr, a.modelChanges, summary.string() + ": model_changes"));

    // 1. Filter every coordinate over the whole record (uniform: one row per window).
    const int n = states.numRows();
    std::vector<double> time(n);
    for (int r = 0; r < n; ++r) time[r] = states.time(r);
    const double dt = (time.back() - time.front()) / double(n - 1);
    const double period = cycle.nextHeelStrike_s - cycle.heelStrike_s;
    StatesReplay replay(model, states, statesPath);  // every coordinate of the model
    // Filtering needs more samples than the filter's reach; very short records are used as they are.
    if (n >= 4 && o.lowPass_Hz < 0.5 / dt)
        replay.transformCoordinates(
            [&](const std::vector<double>& v) { return lowPassZeroLag(v, 1 / dt, o.lowPass_Hz, o.filterOrder); });
    if (!(o.lowPass_Hz < 0.5 / dt) || n < 4)
        a.warnings.push_back("kinematics not filtered: " + std::to_string(n) + " samples at " + std::to_string(1 / dt) +
                             " Hz");

    // Re-pose at every sample: tibia in femur, tendon line in femur.
    const std::vector<TendonBundle> tendon = tendonBundles(model, o, a.warnings);
    const SimTK::MobilizedBody& femur = model.body(model.femurBodyName());
    const SimTK::MobilizedBody& tibia = model.body(model.tibiaBodyName());
    std::vector<SimTK::Transform> X_FT(n);
    std::vector<LineOfAction> lines(n);
    for (int r = 0; r < n; ++r) {
        const SimTK::State& s = replay.pose(r);
        const SimTK::Transform X_GF = femur.getBodyTransform(s);
        X_FT[r] = ~X_GF * tibia.getBodyTransform(s);
        if (!tendon.empty()) lines[r] = tendonLine(model, s, tendon, X_GF);
    }

    // Samples inside the cycle.
    const double tol = 1e-6 * period;
    std::vector<int> rows;
    for (int r = 0; r < n; ++r)
        if (time[r] >= cycle.heelStrike_s - tol && time[r] <= cycle.nextHeelStrike_s + tol) rows.push_back(r);
    if (time.front() > cycle.heelStrike_s + dt || time.back() < cycle.nextHeelStrike_s - dt)
        a.warnings.push_back("the record (" + std::to_string(time.front()) + "-" + std::to_string(time.back()) +
                             " s) does not cover the cycle (" + std::to_string(cycle.heelStrike_s) + "-" +
                             std::to_string(cycle.nextHeelStrike_s) + " s)");
    for (int r : rows) a.time_s.push_back(time[r]);
    a.percent = percentOfCycle(a.time_s, cycle.heelStrike_s, cycle.nextHeelStrike_s);
    auto add = [&](const std::string& name, const std::string& unit, std::vector<double> v) {
        a.series[name] = std::move(v);
        a.units[name] = unit;
        a.seriesOrder.push_back(name);
    };

    // 2. Secondary kinematics from X_FT.
    const SimTK::CoordinateAxis ax0(o.rotationSequence[0]), ax1(o.rotationSequence[1]), ax2(o.rotationSequence[2]);
    for (const GaitKinematicComponent& k : o.kinematics) {
        std::vector<double> v;
        for (int r : rows) {
            const double x = k.component < 3 ? X_FT[r].p()[k.component]
                                             : X_FT[r].R().convertThreeAxesRotationToThreeAngles(
                                                   SimTK::BodyRotationSequence, ax0, ax1, ax2)[k.component - 3];
            v.push_back(k.sign * k.scale * x);
        }
        add(k.name, k.unit, std::move(v));
    }

    // 4. Muscle forces, contact.
    auto pick = [&](const std::vector<double>& col) {
        std::vector<double> v;
        for (int r : rows) v.push_back(col[r]);
        return v;
    };
    if (!o.muscles.empty()) {
        const StoTable forces = readCompanion(folder, "muscle_forces.sto");
        for (const std::string& m : o.muscles)
            add("force." + m, "N", pick(columnAtStates(forces, m, (folder / "muscle_forces.sto").string(), time)));
    }
    if (!o.plateaus.empty() && !fs::exists(folder / "contact.sto"))
        a.warnings.push_back("no contact.sto: the knee has no cartilage contact (e.g. a kinematic knee)");
    else if (!o.plateaus.empty()) {
        const StoTable contact = readCompanion(folder, "contact.sto");
        const std::string cpath = (folder / "contact.sto").string();
        std::vector<double> total(rows.size(), 0.0);
        bool any = false;
        const char* axis[3] = {"_cop_x", "_cop_y", "_cop_z"};
        for (const GaitPlateau& p : o.plateaus) {
            if (!hasColumn(contact, p.name + "_force")) {
                a.warnings.push_back("no contact on plateau '" + p.name + "' (" + cpath + " has no " + p.name +
                                     "_force column: the knee has no cartilage contact)");
                continue;
            }
            any = true;
            const std::vector<double> f = pick(columnAtStates(contact, p.name + "_force", cpath, time));
            const std::vector<double> apAll = columnAtStates(contact, p.name + axis[p.apAxis], cpath, time);
            const std::vector<double> mlAll = columnAtStates(contact, p.name + axis[p.mlAxis], cpath, time);
            std::vector<double> ap = pick(apAll), ml = pick(mlAll);
            for (size_t i = 0; i < f.size(); ++i) {
                total[i] += f[i];
                const bool loaded = f[i] > o.contactThreshold_N;
                ap[i] = loaded ? 1000 * p.apSign * ap[i] : kNaN;
                ml[i] = loaded ? 1000 * p.mlSign * ml[i] : kNaN;
            }
            // 5. Stance path (mm -> m for the path statistics).
            std::vector<double> apm(ap.size()), mlm(ml.size());
            for (size_t i = 0; i < ap.size(); ++i) apm[i] = 1e-3 * ap[i], mlm[i] = 1e-3 * ml[i];
            a.stancePaths[p.name] = centreOfPressurePath(a.time_s, f, apm, mlm, cycle.heelStrike_s - tol,
                                                         cycle.toeOff_s + tol, o.contactThreshold_N);
            add("contact_bw." + p.name, "BW", bw.inBodyWeights(f));
            add("cop_ap." + p.name, "mm", std::move(ap));
            add("cop_ml." + p.name, "mm", std::move(ml));
        }
        if (any) add("contact_bw.total", "BW", bw.inBodyWeights(total));
    }

    // 3. FHA per phase window; the reference point is the knee (tibia origin at the cycle's start).
    const std::vector<PhaseWindow>& phases = o.phases;
    size_t i0 = 0;
    double f0 = 0;
    const SimTK::Vec3 knee_F =
        locate(time, cycle.heelStrike_s, i0, f0) ? interpolatePose(X_FT[i0], X_FT[i0 + 1], f0).p() : X_FT.front().p();
    for (const PhaseWindow& w : phases) {
        GaitPhaseAxis g;
        g.window = w;
        g.ptMomentArm_m = kNaN;
        size_t ia, ib, im;
        double fa, fb, fm;
        const double ta = cycle.heelStrike_s + w.start_percent / 100 * period;
        const double tb = cycle.heelStrike_s + w.end_percent / 100 * period;
        const double tm = 0.5 * (ta + tb);
        if (locate(time, ta, ia, fa) && locate(time, tb, ib, fb) && locate(time, tm, im, fm)) {
            g.axis = finiteHelicalAxis(interpolatePose(X_FT[ia], X_FT[ia + 1], fa),
                                       interpolatePose(X_FT[ib], X_FT[ib + 1], fb), knee_F);
            g.hasIntersection = intersectWithPlane(g.axis, SimTK::Vec3(0), o.sagittalPlaneNormal, g.intersection_m);
            const LineOfAction& l0 = lines[im];
            const LineOfAction& l1 = lines[im + 1];
            if (g.axis.defined && l0.defined && l1.defined) {
                const SimTK::Vec3 p = (1 - fm) * l0.point_m + fm * l1.point_m;
                const SimTK::Vec3 d = (1 - fm) * l0.direction + fm * l1.direction;
                g.ptMomentArm_m = momentArm(g.axis.point_m, g.axis.direction, p, d);  // Eq 8
            }
        } else {
            a.warnings.push_back("phase '" + w.name + "' is outside the record: no helical axis");
        }
        a.phases.push_back(g);
    }

    // 6. Excitation on/off against the reference EMG timing.
    if (!o.emg.empty()) {
        const StoTable ex = readCompanion(folder, "excitations.sto");
        const std::string epath = (folder / "excitations.sto").string();
        for (const GaitEmgReference& ref : o.emg) {
            GaitEmgComparison c;
            c.reference = ref;
            std::vector<double> mean(rows.size(), 0.0);
            for (const std::string& m : ref.modelMuscles) {
                const std::vector<double> v = pick(columnAtStates(ex, m, epath, time));
                for (size_t i = 0; i < v.size(); ++i) mean[i] += v[i] / double(ref.modelMuscles.size());
            }
            if (rows.size() >= 2) {
                c.simulated = onIntervals(a.percent, mean, o.onOff);
                c.agreement = compareOnOff(c.simulated, ref.on_percent);
                c.available = true;
            }
            // .sto labels cannot hold spaces: the series is named after the EMG name, sanitised.
            c.series = "excitation.";
            for (char ch : ref.emg) c.series += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
            a.emg.push_back(c);
            add(c.series, "", std::move(mean));
        }
    }

    // 7. Tracking and reserves over the cycle.
    const fs::path trackingPath = folder / "tracking.sto";
    if (fs::exists(trackingPath)) {
        const StoTable tr = readStoFile(trackingPath.string(), NonFiniteValues::Keep);
        std::unique_ptr<StoTable> res;
        if (fs::exists(folder / "reserves.sto"))
            res = std::make_unique<StoTable>(readStoFile((folder / "reserves.sto").string(), NonFiniteValues::Keep));
        const std::string suffix = "_error";
        for (const std::string& label : tr.labels()) {
            if (label.size() <= suffix.size() || label.compare(label.size() - suffix.size(), suffix.size(), suffix))
                continue;
            GaitCoordinateTracking t;
            t.coordinate = label.substr(0, label.size() - suffix.size());
            const std::vector<double> err = tr.column(label);
            int count = 0;
            for (int r = 0; r < tr.numRows(); ++r) {
                if (tr.time(r) < cycle.heelStrike_s - tol || tr.time(r) > cycle.nextHeelStrike_s + tol) continue;
                t.meanAbsError += std::abs(err[r]);
                t.maxAbsError = std::max(t.maxAbsError, std::abs(err[r]));
                ++count;
            }
            t.meanAbsError = count ? t.meanAbsError / count : kNaN;
            t.rmsReserve = t.peakReserve = kNaN;
            if (res && hasColumn(*res, "reserve_" + t.coordinate)) {
                const std::vector<double> rv = res->column("reserve_" + t.coordinate);
                double sum2 = 0, peak = 0;
                int m = 0;
                for (int r = 0; r < res->numRows(); ++r) {
                    if (res->time(r) < cycle.heelStrike_s - tol || res->time(r) > cycle.nextHeelStrike_s + tol)
                        continue;
                    sum2 += rv[r] * rv[r], peak = std::max(peak, std::abs(rv[r]));
                    ++m;
                }
                if (m) t.rmsReserve = std::sqrt(sum2 / m), t.peakReserve = peak;
            }
            a.tracking.push_back(t);
        }
    } else {
        a.warnings.push_back("no tracking.sto: tracking not reported");
    }
    return a;
}

}  // namespace kneesim
