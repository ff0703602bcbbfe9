#include "kneesim/PressureMaps.h"

#include "ModelChangesJson.h"
#include "ReportFormat.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace kneesim {

namespace fs = std::filesystem;
using detail::fmt;
using detail::num;

namespace {

nlohmann::json vec(const SimTK::Vec3& v) {
    return {num(v[0]), num(v[1]), num(v[2])};
}

std::string g(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

std::string timeLabel(double t) {
    char b[32];
    std::snprintf(b, sizeof b, "t%.4f", t);
    return b;
}

}  // namespace

namespace {
void requireContact(const KneeModel& model) {
    if (!model.contact())
        throw InputError(model.spec().sourceFile, "contact", "the model has no cartilage contact: no pressure map");
}

// A time the table covers, or an InputError naming the option and the span.
void checkCovered(const StoTable& states, const std::string& path, double t, const std::string& what) {
    if (states.numRows() == 0) throw InputError(path, "rows", "no rows: nothing to map");
    const double t0 = states.time(0), t1 = states.time(states.numRows() - 1);
    if (!std::isfinite(t) || t < t0 - 1e-9 || t > t1 + 1e-9)
        throw InputError(what, g(t) + " s", "outside the run: " + path + " covers " + g(t0) + " to " + g(t1) + " s");
}
}  // namespace

// ---- instants -------------------------------------------------------------------------
std::vector<PressureMapInstant> contactForcePeaks(StatesReplay& replay, double from_s, double to_s,
                                                  const std::string& prefix) {
    requireContact(replay.model());
    const CartilageContact& c = *replay.model().contact();
    const int np = c.getNumPlanes();
    std::vector<double> best(np + 1, 0.0);
    std::vector<int> at(np + 1, -1);
    for (int r = 0; r < replay.numRows(); ++r) {
        if (replay.time(r) < from_s - 1e-9 || replay.time(r) > to_s + 1e-9) continue;
        const SimTK::State& s = replay.pose(r);
        double total = 0;
        for (int p = 0; p < np; ++p) {
            const double f = c.getNormalForce(s, p);
            total += f;
            if (f > best[p + 1]) best[p + 1] = f, at[p + 1] = r;
        }
        if (total > best[0]) best[0] = total, at[0] = r;
    }
    std::vector<PressureMapInstant> out;
    for (int k = 0; k <= np; ++k) {
        if (at[k] < 0) continue;
        const std::string what = k == 0 ? "total" : c.getPlane(k - 1).name;
        out.push_back({prefix + "peak_" + what, "peak " + what + " contact force (" + fmt(best[k], 1) + " N)",
                       replay.time(at[k])});
    }
    return out;
}

PressureMapInstant flexionPeak(StatesReplay& replay, double from_s, double to_s, const std::string& prefix) {
    int at = -1;
    double lowest = SimTK::Infinity;
    for (int r = 0; r < replay.numRows(); ++r) {
        if (replay.time(r) < from_s - 1e-9 || replay.time(r) > to_s + 1e-9) continue;
        const SimTK::State& s = replay.pose(r);
        const double ext = s.getQ()[replay.model().extensionQ(s)];
        if (ext < lowest) lowest = ext, at = r;
    }
    if (at < 0)
        throw InputError("pressure maps", "span", "no states.sto row in [" + g(from_s) + ", " + g(to_s) + "] s");
    return {prefix + "peak_flexion", "peak knee flexion (" + fmt(-lowest * 180 / SimTK::Pi, 1) + " deg)",
            replay.time(at)};
}

// ---- writers --------------------------------------------------------------------------
PressureMapRecord writeContactPressureMap(const ContactPressureMap& m, const CartilageContact& contact,
                                          const PressureMapInstant& instant, const std::string& dir) {
    fs::create_directories(dir);
    PressureMapRecord rec;
    rec.instant = instant;
    rec.instant.time_s = m.time_s;
    rec.planes = m.planes;
    for (const ContactPressurePlane& p : m.planes) {
        rec.totalForce_N += p.force_N;
        rec.totalArea_m2 += p.area_m2;
        rec.peakPressure_Pa = std::max(rec.peakPressure_Pa, p.peakPressure_Pa);
    }
    rec.csvFile = instant.label + ".csv";
    rec.jsonFile = instant.label + ".json";

    const int n = int(m.pressure_Pa.size()), np = int(m.planes.size());
    std::ostringstream csv;
    const std::string& M = m.meshBody;
    const std::string& P = m.planeBody;
    csv << "triangle,area_m2";
    for (const std::string& b : {M, P})
        for (const char* a : {"x", "y", "z"}) csv << ",centroid_" << b << "_" << a << "_m";
    for (int k = 0; k < 3; ++k)
        for (const char* a : {"x", "y", "z"}) csv << ",v" << k << "_" << P << "_" << a << "_m";
    csv << ",pressure_Pa";
    for (const ContactPressurePlane& p : m.planes) csv << ",pressure_" << p.name << "_Pa";
    csv << ",plane,plateau\n";
    for (int t = 0; t < n; ++t) {
        csv << t << "," << g(m.area_m2[t]);
        for (const SimTK::Vec3* v : {&m.centroid_mesh_m[t], &m.centroid_plane_m[t]})
            for (int a = 0; a < 3; ++a) csv << "," << g((*v)[a]);
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) csv << "," << g(m.vertices_plane_m[t][k][a]);
        csv << "," << g(m.pressure_Pa[t]);
        int plane = -1;
        std::string names;
        for (int p = 0; p < np; ++p) {
            csv << "," << g(m.planePressure_Pa[p][t]);
            if (!(m.planePressure_Pa[p][t] > 0)) continue;
            if (plane < 0) plane = p;
            names += (names.empty() ? "" : "+") + m.planes[p].name;
        }
        csv << "," << plane << "," << (names.empty() ? "none" : names) << "\n";
    }
    writeTextFileAtomically((fs::path(dir) / rec.csvFile).string(), csv.str());

    nlohmann::json js;
    js["label"] = instant.label;
    js["reason"] = instant.reason;
    js["time_s"] = m.time_s;
    js["mesh_body"] = M;
    js["plane_body"] = P;
    js["triangles_file"] = rec.csvFile;
    nlohmann::json R = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) R.push_back(vec(m.X_PM.R().row(i).transpose()));
    js["mesh_in_plane_body"] = {{"rotation", R}, {"translation_m", vec(m.X_PM.p())}};
    js["total_force_N"] = rec.totalForce_N;
    js["total_area_m2"] = rec.totalArea_m2;
    js["peak_pressure_Pa"] = rec.peakPressure_Pa;
    js["planes"] = nlohmann::json::array();
    for (int p = 0; p < np; ++p) {
        const ContactPressurePlane& pl = m.planes[p];
        const ContactPlane& geo = contact.getPlane(p);
        const SimTK::Vec3 axis2 = SimTK::cross(SimTK::Vec3(geo.normal_T), SimTK::Vec3(geo.axis1_T));
        js["planes"].push_back({{"name", pl.name},
                                {"force_N", pl.force_N},
                                {"area_m2", pl.area_m2},
                                {"triangles", pl.triangles},
                                {"cop_m", vec(pl.cop_plane_m)},
                                {"peak_pressure_Pa", pl.peakPressure_Pa},
                                {"rectangle",
                                 {{"origin_m", vec(geo.origin_T)},
                                  {"normal", vec(SimTK::Vec3(geo.normal_T))},
                                  {"axis1", vec(SimTK::Vec3(geo.axis1_T))},
                                  {"axis2", vec(axis2)},
                                  {"half_length1_m", geo.halfLength1_m},
                                  {"half_length2_m", geo.halfLength2_m}}}});
    }
    writeTextFileAtomically((fs::path(dir) / rec.jsonFile).string(), js.dump(2) + "\n");
    return rec;
}

std::vector<PressureMapRecord> writePressureMaps(StatesReplay& replay, const std::vector<PressureMapInstant>& instants,
                                                 const std::string& dir) {
    const KneeModel& model = replay.model();
    requireContact(model);
    const CartilageContact& contact = *model.contact();
    const std::string meshBody = model.spec().contact.meshBody, planeBody = model.spec().contact.planeBody;
    std::vector<PressureMapRecord> out;
    for (const PressureMapInstant& in : instants) {
        const SimTK::State& s = replay.pose(replay.rowAt(in.time_s, "time"));
        const ContactPressureMap m = calcContactPressureMap(contact, model.matter(), s, meshBody, planeBody);
        out.push_back(writeContactPressureMap(m, contact, in, dir));
    }
    nlohmann::json idx = nlohmann::json::array();
    for (const PressureMapRecord& r : out)
        idx.push_back({{"label", r.instant.label},
                       {"reason", r.instant.reason},
                       {"time_s", r.instant.time_s},
                       {"total_force_N", r.totalForce_N},
                       {"total_area_m2", r.totalArea_m2},
                       {"peak_pressure_Pa", r.peakPressure_Pa},
                       {"triangles_file", r.csvFile},
                       {"instant_file", r.jsonFile}});
    fs::create_directories(dir);
    writeTextFileAtomically((fs::path(dir) / "index.json").string(), nlohmann::json{{"maps", idx}}.dump(2) + "\n");
    return out;
}

void addPressureMapsSection(Report& report, const std::vector<PressureMapRecord>& maps, const std::string& relDir,
                            const std::string& heading, int headingLevel) {
    report.heading(heading, headingLevel);
    if (maps.empty()) {
        report.paragraph("None written.");
        return;
    }
    std::vector<std::vector<ReportCell>> rows;
    for (const PressureMapRecord& r : maps)
        rows.push_back({r.instant.reason, r.instant.time_s, r.totalForce_N, 1e6 * r.totalArea_m2,
                        1e-6 * r.peakPressure_Pa, relDir + "/" + r.csvFile, relDir + "/" + r.instant.label + ".png"});
    report.table("",
                 {{"instant", "instant", "", 3},
                  {"time_s", "t", "s", 4},
                  {"force_N", "force", "N", 4},
                  {"area_mm2", "contact area", "mm^2", 4},
                  {"peak_pressure_MPa", "peak pressure", "MPa", 3},
                  {"table", "table", "", 3},
                  {"figure", "figure", "", 3}},
                 std::move(rows));
}

std::string pressureMapsMarkdown(const std::vector<PressureMapRecord>& maps, const std::string& relDir,
                                 const std::string& heading, int headingLevel) {
    Report r;
    addPressureMapsSection(r, maps, relDir, heading, headingLevel);
    return "\n" + r.markdown() + "\n";
}

std::vector<PressureMapRecord> writePressureMapsForResults(const std::string& resultsDir,
                                                           const std::vector<double>& times_s, std::string outDir) {
    const fs::path dir(resultsDir);
    if (!fs::is_directory(dir)) throw InputError(resultsDir, "", "not a folder");
    const std::string statesPath = (dir / "states.sto").string();
    if (!fs::exists(statesPath)) throw InputError(statesPath, "", "missing: a results folder holds states.sto");
    const std::string summaryPath = (dir / "summary.json").string();
    if (!fs::exists(summaryPath))
        throw InputError(summaryPath, "", "missing: the results folder's summary.json names the model");
    nlohmann::json js;
    try {
        std::ifstream in(summaryPath);
        js = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(summaryPath, "", std::string("not valid JSON: ") + e.what());
    }
    if (!js.is_object() || !js.contains("model") || !js["model"].is_string())
        throw InputError(summaryPath, "model", "expected the model file's path (a string)");
    const std::string modelFile = js["model"].get<std::string>();
    if (!fs::exists(modelFile)) throw InputError(summaryPath, "model", "unknown model: no file " + modelFile);
    const StoTable states = readStoFile(statesPath);
    for (double t : times_s) checkCovered(states, statesPath, t, "--times");  // before the model is built
    KneeModel model(loadChangedModel(modelFile, nullptr, detail::modelChangesFromJson(js, summaryPath),
                                     summaryPath + ": model_changes"));
    StatesReplay replay(model, states, statesPath);
    std::vector<PressureMapInstant> instants;
    for (double t : times_s) instants.push_back({timeLabel(t), "requested", t});
    if (times_s.empty()) {
        const double t0 = replay.time(0), t1 = replay.time(replay.numRows() - 1);
        instants = contactForcePeaks(replay, t0, t1);
        instants.push_back(flexionPeak(replay, t0, t1));
    }
    if (outDir.empty()) outDir = (dir / "pressure_maps").string();
    return writePressureMaps(replay, instants, outDir);
}

}  // namespace kneesim
