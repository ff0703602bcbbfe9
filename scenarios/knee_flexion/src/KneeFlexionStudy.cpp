#include "kneesim/KneeFlexionStudy.h"

#include "CmcSettingsFields.h"
#include "ModelChangesJson.h"
#include "RangeCheck.h"
#include "ReportFormat.h"
#include "StudyFile.h"

#include "kneesim/CoordinateRange.h"
#include "kneesim/InputError.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/ModelFile.h"
#include "kneesim/StoTable.h"
#include "kneesim/TrackedTrajectory.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace kneesim {

std::string defaultKneeFlexionStudyFile() {
    return defaultModelDirectory() + "/studies/knee_flexion.toml";
}

KneeFlexionStudy loadKneeFlexionStudy(const std::string& path) {
    const detail::StudyFile file(path);
    const detail::FieldTable& top = file.top();
    top.allowOnly({"model", "duration_s", "task", "cmc"});
    KneeFlexionStudy st;
    st.studyFile = path;
    st.modelFile = file.resolve(top.reqString("model"));
    st.duration_s = detail::reqInRange(top, "duration_s", 0.01, 600.0);

    const detail::FieldTable t = top.reqTable("task");
    t.allowOnly({"knee_coordinate", "min_flexion_deg", "max_flexion_deg", "frequency_Hz", "knee_kp", "knee_kv",
                 "ankle_coordinate", "ankle_angle_deg", "ankle_kp", "ankle_kv", "reserve_optimal_force_Nm",
                 "held_joints", "held_posture_deg"});
    KneeFlexionTaskOptions& o = st.task;
    o.kneeCoordinate = t.reqString("knee_coordinate");
    o.minFlexion_deg = detail::reqInRange(t, "min_flexion_deg", 0.0, 120.0);
    o.maxFlexion_deg = detail::reqInRange(t, "max_flexion_deg", 0.0, 120.0);
    if (!(o.minFlexion_deg < o.maxFlexion_deg)) t.fail("max_flexion_deg", "must be above min_flexion_deg");
    o.frequency_Hz = detail::reqInRange(t, "frequency_Hz", 0.01, 5.0);
    o.kneeKp = t.reqPositive("knee_kp");
    o.kneeKv = t.reqPositive("knee_kv");
    o.ankleCoordinate = t.reqString("ankle_coordinate");
    o.ankleAngle_deg = detail::reqInRange(t, "ankle_angle_deg", -60.0, 40.0);
    o.ankleKp = t.reqPositive("ankle_kp");
    o.ankleKv = t.reqPositive("ankle_kv");
    o.reserveOptimalForce_Nm = t.reqNonNegative("reserve_optimal_force_Nm");
    o.heldJoints = detail::reqStringList(t, "held_joints");
    const detail::FieldTable posture = t.reqTable("held_posture_deg");
    for (auto&& [key, node] : posture.raw())
        o.heldPosture_deg[std::string(key.str())] = posture.reqNumber(std::string(key.str()));

    const detail::FieldTable c = top.reqTable("cmc");
    c.allowOnly({"window_s", "integrator_accuracy", "capacity", "passive_path", "optimizer", "path_length",
                 "activation_change_time_s"});
    detail::readSharedCmcSettings(c, st.settings);
    st.capacity = detail::reqCapacity(c);
    st.passivePathFile = file.resolve(c.reqString("passive_path"));
    return st;
}

namespace {

CoordinateKind kindOf(const KneeModel& m, const std::string& name) {
    return m.findCoordinate(name).rotational ? CoordinateKind::Rotational : CoordinateKind::Translational;
}

const SimTK::MobilizedBody& loadBody(const KneeModel& m, const std::string& body, const std::string& load,
                                     const std::string& studyFile) {
    if (!m.hasBody(body))
        throw InputError(studyFile, "load '" + load + "'",
                         "body '" + body + "' is not a body of the model '" + m.spec().name + "'");
    return m.body(body);
}

// The study's state-dependent loads as force elements (the subsystem owns them).
void addStudyLoads(KneeModel& model, const KneeFlexionStudy& study) {
    for (const NamedLinearLoad& l : study.linearLoads) {
        const SimTK::MobilizedBody& B = loadBody(model, l.loadedBody, l.name, study.studyFile);
        const AngleLinearLoad load(model.forces(), loadBody(model, l.referenceBody, l.name, study.studyFile), B,
                                   l.params);
        // For viewers: F u_B at the station, as AngleLinearLoad applies it.
        const SimTK::UnitVec3 u_B(l.params.direction_B);
        const SimTK::Vec3 p_B = l.params.station_B_m;
        model.addDrawnLoad([load, B, u_B, p_B](const SimTK::State& s, SimTK::Vec3& point_G, SimTK::Vec3& force_G) {
            force_G = B.getBodyRotation(s) * (load.getForceMagnitude(s) * SimTK::Vec3(u_B));
            point_G = B.findStationLocationInGround(s, p_B);
        });
    }
    for (const NamedTorsionSpring& l : study.torsionSprings)
        AngleTorsionSpring(model.forces(), loadBody(model, l.referenceBody, l.name, study.studyFile),
                           loadBody(model, l.loadedBody, l.name, study.studyFile), l.params);
    if (!study.linearLoads.empty() || !study.torsionSprings.empty()) model.system().realizeTopology();
}

struct SetUp {
    std::unique_ptr<KneeModel> model;
    std::unique_ptr<MuscleCmc> cmc;
    SimTK::State state;
    std::vector<std::string> warnings;
};

SetUp setUp(const KneeFlexionStudy& study) {
    if (study.capacity != "constrained" && study.capacity != "coupled" && study.capacity != "plain")
        throw InputError(study.studyFile, "cmc.capacity",
                         "expected constrained, coupled or plain, got '" + study.capacity + "'");
    SetUp u;
    u.model = std::make_unique<KneeModel>(
        loadChangedModel(study.modelFile, study.model, study.modelChanges, "model changes of " + study.studyFile));
    KneeModel& model = *u.model;
    MuscleCmcSettings settings = study.settings;
    detail::applyCapacity(study.capacity, study.passivePathFile, settings);
    TimeSeriesOptions series;
    series.requiredSpan = TimeSpan{0.0, study.duration_s};
    series.lowPassCutoff_Hz = study.lowPass_Hz;
    KneeFlexionTaskOptions task = study.task;
    for (const auto& [name, file] : study.prescribedFiles) {
        const TrackedTrajectory tr(file, {{name, kindOf(model, name)}}, series);
        task.prescribed[name] = tr.target(name);
        // Refused before any work, as MuscleCmc refuses tracked targets.
        const KneeModel::Coordinate& c = model.findCoordinate(name);
        if (const auto e = findRangeExcursion(c, *task.prescribed[name], 0.0, study.duration_s))
            throw InputError(file, "column '" + name + "'",
                             "the prescribed motion of '" + name + "' " + describeRangeExcursion(c, *e));
        u.warnings.insert(u.warnings.end(), tr.warnings().begin(), tr.warnings().end());
    }
    std::vector<MuscleCmcTarget> targets = setUpKneeFlexionTask(model, task);
    if (!study.targetsFile.empty()) {
        // Columns named like the tracked coordinates replace their targets.
        const StoTable header = readStoFile(study.targetsFile, NonFiniteValues::Keep);
        std::vector<CoordinateColumn> cols;
        for (const MuscleCmcTarget& t : targets)
            for (const std::string& l : header.labels())
                if (l == t.coordinate) cols.push_back({l, kindOf(model, l)});
        if (cols.empty())
            throw InputError(study.targetsFile, "column labels",
                             "no column named " + task.kneeCoordinate + " or " + task.ankleCoordinate);
        const TrackedTrajectory tr(study.targetsFile, cols, series);
        u.warnings.insert(u.warnings.end(), tr.warnings().begin(), tr.warnings().end());
        for (MuscleCmcTarget& t : targets)
            for (const CoordinateColumn& c : cols)
                if (c.label == t.coordinate) t.trajectory = tr.target(c.label);
    }
    if (study.externalLoad) {
        const KneeFlexionExternalLoad& l = *study.externalLoad;
        TimeSeriesOptions lo;
        lo.requiredSpan = TimeSpan{0.0, study.duration_s};
        addExternalLoadSeries(model, l.body.empty() ? model.tibiaBodyName() : l.body, l.file, l.columns, lo);
    }
    addStudyLoads(model, study);
    u.cmc = std::make_unique<MuscleCmc>(model, targets, settings);
    u.state = kneeFlexionTaskInitialState(model, task, &targets);
    return u;
}

}  // namespace

void checkKneeFlexionStudy(const KneeFlexionStudy& st) {
    const std::string who = "knee-flexion study";
    if (!std::isfinite(st.duration_s) || !(st.duration_s > 0))
        throw InputError(st.studyFile, "duration_s", "expected a positive, finite simulated time (s)");
    detail::requireInRange(st.duration_s, 0.01, 600, who, "duration", "s");
    detail::requireInRange(st.settings.window_s, 1e-4, 0.1, who, "window", "s");
    detail::requireInRange(st.settings.integratorAccuracy, 1e-10, 0.1, who, "accuracy", "");
    detail::requireInRange(st.settings.activationChangeTime_s, 0, 1e3, who, "activation change time", "s");
    detail::requireInRange(st.lowPass_Hz, 0, 1e4, who, "low-pass cutoff", "Hz");
    const KneeFlexionTaskOptions& t = st.task;
    detail::requireInRange(t.minFlexion_deg, 0, 120, who, "min flexion", "deg");
    detail::requireInRange(t.maxFlexion_deg, 0, 120, who, "max flexion", "deg");
    detail::requireInRange(t.frequency_Hz, 0.01, 5, who, "frequency", "Hz");
    detail::requireInRange(t.ankleAngle_deg, -60, 40, who, "ankle angle", "deg");
    for (const auto& [name, gain] : {std::pair{"kp", t.kneeKp}, std::pair{"kv", t.kneeKv},
                                     std::pair{"ankle kp", t.ankleKp}, std::pair{"ankle kv", t.ankleKv}})
        detail::requirePositiveUpTo(gain, 1e9, who, name, "");
    detail::requireInRange(t.reserveOptimalForce_Nm, 0, 1e9, who, "reserve", "N m");
}

KneeFlexionResult runKneeFlexionStudy(const KneeFlexionStudy& study, StopToken stop,
                                      const KneeFlexionProgress& progress) {
    checkKneeFlexionStudy(study);  // every front end's values, before any work
    SetUp u;
    try {
        u = setUp(study);
    } catch (const InputError&) {
        throw;
    } catch (const std::invalid_argument& e) {  // an inconsistent external-load description
        throw InputError(study.studyFile, "external load", e.what());
    } catch (const std::exception& e) {  // e.g. a muscle with no fiber equilibrium at the start posture
        throw CmcError(0.0, std::string("setting up the task: ") + e.what());
    }
    KneeFlexionResult r;
    r.model = std::move(u.model);
    r.cmc = std::move(u.cmc);
    r.warnings = std::move(u.warnings);
    r.recorder = std::make_unique<CmcRecorder>(*r.model, *r.cmc);
    SimTK::State& s = u.state;
    const auto t0 = std::chrono::steady_clock::now();
    auto tw = t0;
    // Out-of-range targets are bad input, found before the start posture is solved.
    r.cmc->checkTargetsWithinRanges(s.getTime(), study.duration_s);
    try {
        r.cmc->initializeActivations(s);
        const bool reachedEnd = r.cmc->run(
            s, study.duration_s,
            [&](const SimTK::State& st, const MuscleCmcWindow& w) {
                const auto now = std::chrono::steady_clock::now();
                r.recorder->record(st, w, std::chrono::duration<double>(now - tw).count());
                tw = now;
                if (progress.report && progress.every > 0 && r.recorder->numWindows() % progress.every == 0)
                    progress.report(st, w, std::chrono::duration<double>(now - t0).count());
                if (progress.frame) progress.frame(*r.model, st);
            },
            stop.flag());
        r.outcome.interrupted = !reachedEnd;
    } catch (const CmcError& e) {
        r.outcome.failed = true;
        r.outcome.failure = {e.time(), e.what()};
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.simulated_s = s.getTime();
    return r;
}

void writeKneeFlexionResults(const KneeFlexionStudy& study, const KneeFlexionResult& r, const std::string& dir) {
    r.recorder->write(dir);
    const KneeFlexionTaskOptions& o = study.task;
    const CmcRecorder& rec = *r.recorder;
    std::string posture;
    for (const auto& [name, deg] : o.heldPosture_deg)
        posture += (posture.empty() ? "" : ", ") + name + " " + formatSignificant(deg, 3) + " deg";
    Report rep;
    rep.heading("CMC knee-flexion task");
    rep.pathFact("model", "Model", study.modelFile);
    detail::addModelChanges(rep, study.modelChanges);
    rep.pathFact("study", "Study", study.studyFile);
    rep.fact("capacity_mode", "Capacity mode", study.capacity);
    rep.fact("", "Task",
             "knee flexion " + formatSignificant(o.minFlexion_deg, 3) + "-" + formatSignificant(o.maxFlexion_deg, 3) +
                 " deg at " + formatSignificant(o.frequency_Hz, 3) + " Hz; ankle at " +
                 formatSignificant(o.ankleAngle_deg, 3) + " deg; " + posture + " (held)");
    rep.fact("simulated_s", "Simulated", r.simulated_s, "s", 4);
    rep.value("windows", int(rec.numWindows()));
    rep.fact("", "Windows", std::to_string(rec.numWindows()));
    rep.fact("wall_s", "Wall time", r.wall_s, "s", 3);
    rep.fact("", "Wall-s per simulated s", r.simulated_s > 0 ? r.wall_s / r.simulated_s : 0.0, "", 3);
    rep.value("failed", r.outcome.failed);
    rep.value("interrupted", r.outcome.interrupted);
    if (r.outcome.failed) {
        rep.paragraph("**FAILED:** " + r.outcome.failure.cause);
        rep.value("failure", r.outcome.failure.cause);
        rep.value("failure_time_s", r.outcome.failure.time_s);
    }
    if (r.outcome.interrupted) rep.paragraph("**INTERRUPTED** at t = " + formatSignificant(r.simulated_s, 4) + " s");
    detail::addTrackingTable(rep, "tracking", rec.summarize(0.0));
    rep.paragraph(
        "Files: states.sto, kinematics.sto, excitations.sto, activations.sto, muscle_forces.sto, "
        "ligament_forces.sto, contact.sto, tracking.sto, reserves.sto, optimizer.sto (one row per " +
        formatSignificant(study.settings.window_s * 1000, 3) + " ms window).");
    rep.write(dir);
}

std::string kneeFlexionConsoleReport(const KneeFlexionResult& r) {
    return detail::cmcConsoleReport(std::string(), *r.cmc, *r.recorder, r.simulated_s, r.wall_s, 0.0);
}

}  // namespace kneesim
