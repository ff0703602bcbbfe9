#include "kneesim/GaitStudy.h"

#include "CmcSettingsFields.h"
#include "ModelChangesJson.h"
#include "RangeCheck.h"
#include "ReportFormat.h"
#include "StudyFile.h"

#include "kneesim/CoordinateRange.h"
#include "kneesim/ExternalLoadSeries.h"
#include "kneesim/InputError.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/ModelFile.h"
#include "kneesim/Report.h"
#include "kneesim/StoTable.h"
#include "kneesim/TimeSeriesColumns.h"
#include "kneesim/ZeroLagButterworth.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace kneesim {

std::string defaultGaitStudyFile() {
    return defaultModelDirectory() + "/studies/gait.toml";
}

const GaitKnee& GaitStudy::knee(const std::string& name) const {
    std::string all;
    for (const GaitKnee& k : knees) {
        if (k.name == name) return k;
        all += (all.empty() ? "" : ", ") + k.name;
    }
    throw InputError(studyFile, "knees", "no knee '" + name + "' (the study's knees: " + all + ")");
}

GaitStudy loadGaitStudy(const std::string& path) {
    const detail::StudyFile file(path);
    const detail::FieldTable& top = file.top();
    top.allowOnly({"report", "trial", "task", "knees", "subject", "cmc"});
    GaitStudy st;
    st.studyFile = path;
    st.reportFile = file.resolve(top.reqString("report"));

    const detail::FieldTable tr = top.reqTable("trial");
    tr.allowOnly({"ik", "external_loads", "mapping", "lowpass_cutoff_Hz", "lowpass_order", "threshold_N"});
    st.ikFile = file.resolve(tr.reqString("ik"));
    st.externalLoadsFile = file.resolve(tr.reqString("external_loads"));
    st.mappingFile = file.resolve(tr.reqString("mapping"));
    st.lowPass_Hz = detail::reqInRange(tr, "lowpass_cutoff_Hz", 0.0, 1e3);
    st.lowPassOrder = detail::reqInteger(tr, "lowpass_order", 1, 8);
    st.threshold_N = detail::reqInRange(tr, "threshold_N", 1e-3, 1e5);

    const detail::FieldTable t = top.reqTable("task");
    t.allowOnly({"tracked", "kp", "kv", "prescribed", "reserve_optimal_force_Nm", "lead_in_s"});
    const std::vector<std::string> tracked = detail::reqStringList(t, "tracked");
    const std::vector<double> kp = detail::reqNumberList(t, "kp", 1e-6, 1e6);
    const std::vector<double> kv = detail::reqNumberList(t, "kv", 1e-6, 1e6);
    if (tracked.empty()) t.fail("tracked", "expected at least one coordinate");
    if (kp.size() != tracked.size()) t.fail("kp", "expected one gain per tracked coordinate");
    if (kv.size() != tracked.size()) t.fail("kv", "expected one gain per tracked coordinate");
    for (std::size_t i = 0; i < tracked.size(); ++i) st.tracked.push_back({tracked[i], kp[i], kv[i]});
    st.prescribed = detail::reqStringList(t, "prescribed");
    st.reserveOptimalForce_Nm = t.reqNonNegative("reserve_optimal_force_Nm");
    st.leadIn_s = detail::reqInRange(t, "lead_in_s", 0.0, 1.0);

    // [knees]: `order` lists the knees (runs, folders and figures in that
    // order; TOML tables have no order of their own), each a table of its own.
    const detail::FieldTable k = top.reqTable("knees");
    const std::vector<std::string> order = detail::reqStringList(k, "order");
    if (order.empty()) k.fail("order", "expected at least one knee");
    std::vector<std::string> allowed = {"order"};
    for (const std::string& name : order) {
        if (std::find(allowed.begin(), allowed.end(), name) != allowed.end())
            k.fail("order", "'" + name + "' is listed twice");
        allowed.push_back(name);
        const detail::FieldTable kt = k.reqTable(name);
        kt.allowOnly({"model", "capacity"});
        GaitKnee g;
        g.name = name;
        g.modelFile = file.resolve(kt.reqString("model"));
        g.capacity = detail::reqCapacity(kt);
        st.knees.push_back(g);
    }
    k.allowOnly(allowed);  // a knee table not in `order` is refused

    const detail::FieldTable sub = top.reqTable("subject");
    sub.allowOnly({"body_weight_N"});
    st.bodyWeight_N = detail::reqInRange(sub, "body_weight_N", 1.0, 1e4);

    const detail::FieldTable c = top.reqTable("cmc");
    c.allowOnly({"window_s", "integrator_accuracy", "passive_path", "optimizer", "path_length",
                 "activation_change_time_s", "loads_at", "knee_pose"});
    detail::readSharedCmcSettings(c, st.settings);
    st.passivePathFile = file.resolve(c.reqString("passive_path"));
    const std::string loadsAt = c.reqString("loads_at");
    if (loadsAt != "window_end" && loadsAt != "window_start") c.fail("loads_at", "expected window_end or window_start");
    st.settings.timeDependentLoadsAtWindowEnd = loadsAt == "window_end";
    // The 6-dof knees' free coordinates in the window-end linearization
    // (MuscleCmcSettings::kneePose; the passive path is passive_path's table,
    // loaded with the knee's model in runGaitKnee).
    const std::string kneePose = c.reqString("knee_pose");
    if (kneePose != "start" && kneePose != "speeds" && kneePose != "passive_path")
        c.fail("knee_pose", "expected start, speeds or passive_path, got '" + kneePose + "'");
    st.settings.kneePose = kneePose == "speeds"         ? MuscleCmcSettings::KneePose::Speeds
                           : kneePose == "passive_path" ? MuscleCmcSettings::KneePose::PassivePath
                                                        : MuscleCmcSettings::KneePose::Start;
    return st;
}

namespace {

// The trial's files and its cycle: what needs no model.
struct TrialFiles {
    TrialMapping mapping;
    ExternalLoadsFile loads;
    std::string grfPath;
    GaitCycle cycle;
    std::vector<double> ikTime_s;
    StoTable ik{"", {}};
};

TrialFiles readTrialFiles(const GaitStudy& st) {
    TrialFiles f;
    f.mapping = readTrialMapping(st.mappingFile);
    f.loads = readExternalLoadsFile(st.externalLoadsFile);
    f.grfPath = st.grfFile.empty() ? f.loads.datafilePath() : st.grfFile;
    if (f.grfPath.empty())
        throw InputError(st.externalLoadsFile, "<datafile>", "no GRF file named (and none given with --grf)");
    if (!std::filesystem::exists(f.grfPath))
        throw InputError(f.grfPath, "",
                         "the GRF file does not exist (named by " +
                             (st.grfFile.empty() ? st.externalLoadsFile + " <datafile>" : "--grf") + ")");
    const StoTable grf = readStoFile(f.grfPath, NonFiniteValues::Keep);
    GaitEventOptions events = f.mapping.events;
    events.threshold_N = st.threshold_N;
    if (!(events.hysteresis_N < events.threshold_N))
        throw InputError(st.studyFile, "trial.threshold_N",
                         "must exceed the mapping's hysteresis_N (" + std::to_string(events.hysteresis_N) + " N)");
    const VerticalForce foot = footVerticalForce(grf, f.grfPath, f.loads, f.mapping.foot, f.mapping.verticalAxis);
    std::optional<VerticalForce> other;
    if (!f.mapping.otherFoot.empty() && events.allowContralateralStride)
        other = footVerticalForce(grf, f.grfPath, f.loads, f.mapping.otherFoot, f.mapping.verticalAxis);
    f.cycle = findGaitCycle(foot, f.mapping.foot, events, other ? &*other : nullptr);
    if (!std::filesystem::exists(st.ikFile)) throw InputError(st.ikFile, "", "the IK file does not exist");
    f.ik = readStoFile(st.ikFile, NonFiniteValues::Keep);
    for (int r = 0; r < f.ik.numRows(); ++r) f.ikTime_s.push_back(f.ik.time(r));
    checkTrialTimes(f.ikTime_s, st.ikFile, foot.time_s, f.grfPath, f.cycle);
    return f;
}

double simulatedEnd(const GaitStudy& st, const GaitCycle& c) {
    double span = c.duration_s() * std::min(1.0, st.cycleFraction);
    if (st.duration_s > 0) span = std::min(span, st.duration_s);
    return c.start_s + span;
}

// Uniform sampling (the zero-lag filter's requirement), with the file named.
double sampleRate_Hz(const std::vector<double>& t, const std::string& path) {
    const double dt = (t.back() - t.front()) / double(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i)
        if (std::abs((t[i] - t[i - 1]) - dt) > 1e-3 * dt + 1e-9)
            throw InputError(path, "time at " + std::to_string(t[i]) + " s",
                             "rows are not uniformly sampled (needed for the low-pass filter)");
    return 1.0 / dt;
}

std::string loadFrameBody(const ExternalForceEntry& e, const std::string& expressedIn, const std::string& loadsFile,
                          LoadFrame& frame) {
    if (expressedIn == "ground") {
        frame = LoadFrame::Ground;
        return "";
    }
    if (expressedIn == e.appliedToBody) {
        frame = LoadFrame::Body;
        return "";
    }
    throw InputError(loadsFile, "line " + std::to_string(e.line) + ", ExternalForce '" + e.name + "'",
                     "expressed in '" + expressedIn + "': only ground or the loaded body itself are supported");
}

}  // namespace

void checkGaitStudy(const GaitStudy& st) {
    // 0: the whole cycle; otherwise a span after heel strike.
    if (st.duration_s != 0) detail::requireInRange(st.duration_s, 0.01, 10, "gait study", "duration", "s");
    detail::requireInRange(st.cycleFraction, 0.01, 1, "gait study", "cycle fraction", "");
}

GaitCycle findStudyGaitCycle(const GaitStudy& study) {
    checkGaitStudy(study);
    return readTrialFiles(study).cycle;
}

GaitTrial loadGaitTrial(const GaitStudy& st, const KneeModel& model) {
    TrialFiles f = readTrialFiles(st);
    GaitTrial g;
    g.ikFile = st.ikFile;
    g.grfFile = f.grfPath;
    g.externalLoadsFile = st.externalLoadsFile;
    g.mappingFile = st.mappingFile;
    g.cycle = f.cycle;
    g.simulatedStart_s = f.cycle.start_s - st.leadIn_s;
    g.simulatedEnd_s = simulatedEnd(st, f.cycle);
    if (g.simulatedStart_s < f.ikTime_s.front())
        throw InputError(st.ikFile, "time",
                         "starts at " + std::to_string(f.ikTime_s.front()) + " s, after the simulation's start " +
                             std::to_string(g.simulatedStart_s) + " s (heel strike " + std::to_string(f.cycle.start_s) +
                             " s - lead-in " + std::to_string(st.leadIn_s) + " s)");
    std::vector<std::string> coords, required;
    for (const KneeModel::Coordinate& c : model.coordinates()) coords.push_back(c.name);
    for (const GaitTrackedCoordinate& t : st.tracked) required.push_back(t.coordinate);
    required.insert(required.end(), st.prescribed.begin(), st.prescribed.end());
    const ModelCoordinateSeries q = applyTrialMapping(f.ik, st.ikFile, f.mapping, coords, required);
    std::vector<std::string> bodies;
    for (const BodySpec& b : model.spec().bodies) bodies.push_back(b.name);
    g.modelForces = modelExternalForces(f.loads, f.mapping, bodies);
    if (g.modelForces.empty())
        throw InputError(st.externalLoadsFile, "ExternalForce",
                         "no entry acts on a body of the model (the mapping's bodies)");
    // A ground reaction acts at its centre of pressure: an entry without one
    // would put the whole GRF at the foot's origin (OpenSim's default) and
    // silently change every joint moment.
    for (const ExternalForceEntry& e : g.modelForces)
        if (e.pointIdentifier.empty())
            throw InputError(st.externalLoadsFile,
                             "line " + std::to_string(e.line) + ": ExternalForce '" + e.name + "'",
                             "no <point_identifier>: a ground reaction on '" + e.appliedToBody +
                                 "' needs its centre-of-pressure columns (without them the force would act at the "
                                 "body's origin)");
    // Low-pass (zero lag), then a C2 spline per coordinate (value, speed, acceleration).
    TimeSeriesColumns cols;
    cols.path = st.ikFile;
    cols.time_s = q.time_s;
    const double fs = sampleRate_Hz(q.time_s, st.ikFile);
    for (const std::string& name : required) {
        cols.labels.push_back(name);
        const std::vector<double>& v = q.of(name);
        cols.values.push_back(st.lowPass_Hz > 0 ? lowPassZeroLag(v, fs, st.lowPass_Hz, st.lowPassOrder) : v);
    }
    for (std::size_t k = 0; k < required.size(); ++k) {
        g.trajectories[required[k]] = splineThroughColumn(cols, int(k));
        const KneeModel::Coordinate& c = model.findCoordinate(required[k]);
        if (const auto e = findRangeExcursion(c, *g.trajectories[required[k]], g.simulatedStart_s, g.simulatedEnd_s))
            throw InputError(st.ikFile, "coordinate '" + required[k] + "' (mapped from the trial)",
                             "the trial's " + required[k] + " " + describeRangeExcursion(c, *e) + " (model " +
                                 model.spec().sourceFile + ")");
    }
    g.mapping = std::move(f.mapping);
    g.loads = std::move(f.loads);
    return g;
}

std::vector<GaitAppliedLoad> addGaitTrialLoads(const GaitStudy& st, const GaitTrial& tr, KneeModel& model) {
    std::vector<GaitAppliedLoad> loads;
    for (const ExternalForceEntry& e : tr.modelForces) {
        ExternalLoadColumns cols;
        cols.forceIdentifier = e.forceIdentifier;
        cols.pointIdentifier = e.pointIdentifier;
        cols.torqueIdentifier = e.torqueIdentifier;
        loadFrameBody(e, e.forceExpressedInBody, st.externalLoadsFile, cols.forceExpressedIn);
        loadFrameBody(e, e.pointExpressedInBody, st.externalLoadsFile, cols.pointExpressedIn);
        TimeSeriesOptions lo;
        lo.requiredSpan = TimeSpan{tr.simulatedStart_s, tr.simulatedEnd_s};
        loads.push_back({addExternalLoadSeries(model, e.appliedToBody, tr.grfFile, cols, lo), e.appliedToBody,
                         cols.forceExpressedIn == LoadFrame::Ground && cols.pointExpressedIn == LoadFrame::Ground});
    }
    return loads;
}

int addRecordedGaitLoads(const std::string& summaryJsonFile, KneeModel& model) {
    std::ifstream in(summaryJsonFile);
    const nlohmann::json js = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (js.is_discarded() || !js.is_object()) throw InputError(summaryJsonFile, "summary.json", "not valid JSON");
    if (!js.contains("study") || !js["study"].is_string() || !js.contains("trial") || !js["trial"].is_object())
        return 0;  // not a gait knee's summary
    const nlohmann::json& t = js["trial"];
    auto file = [&](const char* key) {
        if (!t.contains(key) || !t[key].is_string())
            throw InputError(summaryJsonFile, std::string("trial.") + key, "missing: the gait run's trial file");
        return t[key].get<std::string>();
    };
    GaitStudy st = loadGaitStudy(js["study"].get<std::string>());
    st.ikFile = file("ik");
    st.externalLoadsFile = file("external_loads");
    st.grfFile = file("grf");
    st.mappingFile = file("mapping");
    const GaitTrial tr = loadGaitTrial(st, model);
    return int(addGaitTrialLoads(st, tr, model).size());
}

GaitKneeResult runGaitKnee(const GaitStudy& st, const std::string& kneeName, StopToken stop,
                           const GaitProgress& progress) {
    checkGaitStudy(st);  // every front end's values, before any work
    const GaitKnee& knee = st.knee(kneeName);
    GaitKneeResult r;
    r.knee = kneeName;
    std::vector<GaitAppliedLoad> grf;  // inGround: force and point in ground, the CoP check below applies
    SimTK::State s;
    try {
        r.model = std::make_unique<KneeModel>(loadChangedModel(knee.modelFile, knee.model, st.modelChanges,
                                                               "model changes of the " + kneeName + " knee"));
        KneeModel& model = *r.model;
        r.trial = loadGaitTrial(st, model);
        const GaitTrial& tr = r.trial;
        grf = addGaitTrialLoads(st, tr, model);  // the modelled foot's plates
        GaitTaskOptions o;
        o.tracked = st.tracked;
        o.prescribed = st.prescribed;
        o.trajectories = tr.trajectories;
        o.reserveOptimalForce_Nm = st.reserveOptimalForce_Nm;
        o.origin = st.studyFile;
        const std::vector<MuscleCmcTarget> targets = setUpGaitTask(model, o);
        MuscleCmcSettings settings = st.settings;
        detail::applyCapacity(knee.capacity, st.passivePathFile, settings);
        if (settings.kneePose == MuscleCmcSettings::KneePose::PassivePath && model.hasTibiofemoralJoint())
            settings.kneePosePath =
                settings.passivePath ? settings.passivePath
                                     : std::make_shared<KinematicKneeTable>(loadKinematicKneeTable(st.passivePathFile));
        r.cmc = std::make_unique<MuscleCmc>(model, targets, settings);
        s = gaitTaskInitialState(model, o, tr.simulatedStart_s);
    } catch (const InputError&) {
        throw;
    } catch (const std::invalid_argument& e) {
        throw InputError(st.studyFile, "knee '" + kneeName + "'", e.what());
    } catch (const std::exception& e) {
        throw CmcError(r.trial.simulatedStart_s, std::string("setting up the gait task: ") + e.what());
    }
    r.recorder = std::make_unique<CmcRecorder>(*r.model, *r.cmc);
    r.cmc->checkTargetsWithinRanges(s.getTime(), r.trial.simulatedEnd_s);
    const auto t0 = std::chrono::steady_clock::now();
    auto tw = t0;
    int copSamples = 0;
    double copSum = 0;
    const double loaded_N = r.trial.cycle.threshold_N;
    // The lab's vertical axis (the mapping's) and the two horizontal ones; the
    // foot bodies resolved once (the observer runs every window).
    const int up = r.trial.mapping.verticalAxis == "x" ? 0 : r.trial.mapping.verticalAxis == "z" ? 2 : 1;
    const int h1 = (up + 1) % 3, h2 = (up + 2) % 3;
    std::vector<const SimTK::MobilizedBody*> grfFeet;
    for (const GaitAppliedLoad& l : grf) grfFeet.push_back(&r.model->body(l.body));
    try {
        r.cmc->initializeActivations(s);
        const bool reachedEnd = r.cmc->run(
            s, r.trial.simulatedEnd_s,
            [&](const SimTK::State& w, const MuscleCmcWindow& win) {
                const auto now = std::chrono::steady_clock::now();
                r.recorder->record(w, win, std::chrono::duration<double>(now - tw).count());
                tw = now;
                if (w.getSystemStage() >= SimTK::Stage::Position)
                    for (std::size_t i = 0; i < grf.size(); ++i) {  // measured CoP vs the model's foot
                        if (!grf[i].inGround) continue;
                        const ExternalLoadSample l = grf[i].series.sampleAt(w.getTime());
                        if (l.force_N[up] < loaded_N) continue;
                        const SimTK::Vec3 foot = grfFeet[i]->getBodyOriginLocation(w);
                        const double d = std::hypot(l.point_m[h1] - foot[h1], l.point_m[h2] - foot[h2]);
                        r.copDistanceMax_m = std::max(r.copDistanceMax_m, d);
                        copSum += d;
                        ++copSamples;
                    }
                if (progress.report && progress.every > 0 && r.recorder->numWindows() % progress.every == 0)
                    progress.report(*r.model, w, win, std::chrono::duration<double>(now - t0).count());
                if (progress.frame) progress.frame(*r.model, w);
            },
            stop.flag());
        r.outcome.interrupted = !reachedEnd;
    } catch (const CmcError& e) {
        r.outcome.failed = true;
        r.outcome.failure = {e.time(), e.what()};
    }
    r.copDistanceMean_m = copSamples ? copSum / copSamples : 0;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.simulated_s = s.getTime() - r.trial.simulatedStart_s;
    return r;
}

namespace {

// Where a window's CPU time went, per simulated second, into report key "cpu".
void addCpuBreakdown(Report& rep, const MuscleCmcStats& st, double T) {
    T = T > 0 ? T : 1.0;
    const double cpu =
        st.desiredAccelerations_s + st.linearize_s + st.bounds_s + st.optimize_s + st.excitations_s + st.integrate_s;
    rep.value("cpu.cpu_s_per_simulated_s", cpu / T);
    rep.value("cpu.linearize", st.linearize_s / T);
    rep.value("cpu.bounds", st.bounds_s / T);
    rep.value("cpu.optimize", st.optimize_s / T);
    rep.value("cpu.excitations", st.excitations_s / T);
    rep.value("cpu.integrate", st.integrate_s / T);
    rep.value("cpu.realizations_per_simulated_s", st.realizations / T);
    rep.value("cpu.steps_taken_per_simulated_s", st.stepsTaken / T);
    rep.value("cpu.optimizer_iterations_per_window", st.windows ? double(st.optimizerIterations) / st.windows : 0.0);
    rep.value("cpu.ipopt_fallbacks", int(st.ipoptFallbacks));
}

}  // namespace

void writeGaitKneeResults(const GaitStudy& st, const GaitKneeResult& r, const std::string& dir) {
    r.recorder->write(dir);
    const GaitKnee& knee = st.knee(r.knee);
    const GaitCycle& c = r.trial.cycle;
    const double perSim = r.simulated_s > 0 ? r.wall_s / r.simulated_s : 0;
    Report rep;
    rep.heading("Gait (seed Chapter 5): " + r.knee + " knee");
    rep.value("knee", r.knee);
    rep.pathFact("model", "Model", knee.modelFile);
    detail::addModelChanges(rep, st.modelChanges);
    rep.fact("capacity_mode", "Capacity mode", knee.capacity);
    rep.pathFact("study", "Study", st.studyFile);
    // The trial's files: readers (the viewer's replay, kneesim-gait-report) resolve them.
    rep.value("trial.ik", r.trial.ikFile);
    rep.value("trial.grf", r.trial.grfFile);
    rep.value("trial.external_loads", r.trial.externalLoadsFile);
    rep.value("trial.mapping", r.trial.mappingFile);
    rep.pathFact("", "Trial (IK)", r.trial.ikFile);
    rep.fact("heel_strike_s", "Heel strike", c.start_s, "s", 5);
    rep.fact("toe_off_s", "Toe-off", c.toeOff_s, "s", 5);
    rep.fact("next_heel_strike_s", "Next heel strike", c.end_s, "s", 5);
    rep.fact("", "Heel-strike threshold (vertical GRF)", c.threshold_N, "N", 3);
    rep.fact("simulated_from_s", "Simulated from", r.trial.simulatedStart_s, "s", 5);
    rep.fact("simulated_to_s", "Simulated to", r.trial.simulatedStart_s + r.simulated_s, "s", 5);
    rep.value("planned_to_s", r.trial.simulatedEnd_s);
    rep.fact("lead_in_s", "Lead-in before heel strike", st.leadIn_s, "s", 3);
    rep.value("simulated_s", r.simulated_s);
    rep.value("windows", int(r.recorder->numWindows()));
    rep.fact("", "Windows", std::to_string(int(r.recorder->numWindows())));
    rep.fact("wall_s", "Wall time", r.wall_s, "s", 3);
    rep.fact("wall_s_per_simulated_s", "Wall-s per simulated s", perSim, "", 3);
    addCpuBreakdown(rep, r.cmc->stats(), r.simulated_s);
    rep.value("outcome", std::string(r.outcome.failed        ? "failed"
                                     : r.outcome.interrupted ? "interrupted"
                                                             : "completed"));
    rep.fact("grf_cop_to_foot_origin_m.max", "GRF centre of pressure to the model's foot origin, max (loaded windows)",
             r.copDistanceMax_m, "m", 3);
    rep.fact("grf_cop_to_foot_origin_m.mean", "GRF centre of pressure to the model's foot origin, mean",
             r.copDistanceMean_m, "m", 3);
    if (r.outcome.failed) {
        rep.paragraph("**FAILED:** " + r.outcome.failure.cause);
        rep.value("failure", r.outcome.failure.cause);
        rep.value("failure_time_s", r.outcome.failure.time_s);
    }
    if (r.outcome.interrupted) rep.paragraph("**INTERRUPTED**");
    rep.value("tracking_from_s", c.start_s);
    detail::addTrackingTable(rep, "tracking", r.recorder->summarize(c.start_s), "Over the cycle (t >= heel strike):");
    rep.paragraph("```\n" + gaitKneeConsoleReport(r) + "\n```");
    rep.write(dir);
}

void writeGaitCycleJson(const GaitStudy& st, const GaitCycle& c, const std::string& file) {
    const nlohmann::json js = {{"foot", c.foot},
                               {"heel_strike_s", c.start_s},
                               {"toe_off_s", c.toeOff_s},
                               {"next_heel_strike_s", c.end_s},
                               {"threshold_N", c.threshold_N},
                               {"body_weight_N", st.bodyWeight_N},
                               {"end_from_contralateral_stride", c.endFromContralateralStride},
                               {"grf_columns", c.columns}};
    writeTextFileAtomically(file, js.dump(2) + "\n");
}

std::string gaitKneeConsoleReport(const GaitKneeResult& r) {
    return detail::cmcConsoleReport(r.knee, *r.cmc, *r.recorder, r.simulated_s, r.wall_s, r.trial.cycle.start_s);
}

}  // namespace kneesim
