#pragma once
// Bad gait trials for RELIABILITY.md's table (kneesim-gait rows), each made
// from the built-in trial (models/gait, overground_17) with one defect:
//   gait_grf_short.mot            the GRF file ends at 2.0 s, before the cycle's end (2.31 s)
//   gait_grf_no_heel_strike.mot   the right foot's plate (FP2) reads 0 throughout
//   gait_ik_ms.mot                the IK time column in milliseconds (disagrees with the GRF's)
//   gait_ik_nan.mot               knee_flex_r is nan at 1.5 s (inside the cycle)
//   gait_mapping_no_knee.toml     the mapping without its knee_flex_r -> knee_flexion entry
//   gait_ext_loads_torso.xml      an entry FP4 on 'torso', a body neither mapped nor ignored
//   gait_ext_loads_twice.xml      FP2's columns on calcn_r a second time (FP2b): the GRF would count twice
//   gait_ext_loads_typo.xml       FP1 with <point_expresed_in_body> (misspelt; its default was taken)
//   gait_ext_loads_no_point.xml   FP2 (the right foot's plate) with an empty <point_identifier>
#include "TestFolder.h"

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace kneesim::test {

/// Each data row of a .mot/.sto text (after "endheader" and the labels) through `edit` (fields split on
/// whitespace, time first); rows for which `keep` is false are dropped.
inline std::string editMotRows(const std::string& text, const std::function<void(std::vector<std::string>&)>& edit,
                               const std::function<bool(double)>& keep = {}) {
    std::istringstream in(text);
    std::ostringstream out;
    std::string line;
    int afterHeader = -1;
    while (std::getline(in, line)) {
        if (afterHeader < 0) {
            out << line << "\n";
            if (line.rfind("endheader", 0) == 0) afterHeader = 0;
            continue;
        }
        if (afterHeader++ == 0 || line.find_first_not_of(" \t\r") == std::string::npos) {  // the labels
            out << line << "\n";
            continue;
        }
        std::istringstream f(line);
        std::vector<std::string> v;
        for (std::string w; f >> w;) v.push_back(w);
        if (keep && !keep(std::stod(v[0]))) continue;
        edit(v);
        for (size_t i = 0; i < v.size(); ++i) out << (i ? "\t" : "") << v[i];
        out << "\n";
    }
    return out.str();
}

/// The column index of `label` in a .mot text's label row.
inline size_t motColumn(const std::string& text, const std::string& label) {
    std::istringstream in(text);
    std::string line;
    bool next = false;
    while (std::getline(in, line)) {
        if (next) {
            std::istringstream f(line);
            size_t i = 0;
            for (std::string w; f >> w; ++i)
                if (w == label) return i;
            break;
        }
        next = line.rfind("endheader", 0) == 0;
    }
    return size_t(-1);
}

inline void writeGaitFixtures(const std::filesystem::path& f, const std::filesystem::path& modelDir) {
    const std::filesystem::path gait = modelDir / "gait";
    const std::string grf = readFile(gait / "overground_17_grf.mot"), ik = readFile(gait / "overground_17_ik.mot");
    writeFile(f / "gait_grf_short.mot", editMotRows(
                                            grf, [](std::vector<std::string>&) {}, [](double t) { return t <= 2.0; }));
    std::vector<size_t> fp2;
    for (const char* c :
         {"ground_force_2_vx", "ground_force_2_vy", "ground_force_2_vz", "ground_force_2_px", "ground_force_2_py",
          "ground_force_2_pz", "ground_torque_2_x", "ground_torque_2_y", "ground_torque_2_z"})
        fp2.push_back(motColumn(grf, c));
    writeFile(f / "gait_grf_no_heel_strike.mot", editMotRows(grf, [&](std::vector<std::string>& v) {
                  for (size_t c : fp2) v[c] = "0";
              }));
    writeFile(f / "gait_ik_ms.mot",
              editMotRows(ik, [](std::vector<std::string>& v) { v[0] = std::to_string(std::stod(v[0]) * 1000); }));
    const size_t knee = motColumn(ik, "knee_flex_r");
    writeFile(f / "gait_ik_nan.mot", editMotRows(ik, [&](std::vector<std::string>& v) {
                  if (std::abs(std::stod(v[0]) - 1.5) < 1e-6) v[knee] = "nan";
              }));
    std::string mapping = readFile(gait / "overground_17_mapping.toml");
    const size_t a = mapping.find("[[coordinates]]\ntrial = \"knee_flex_r\"");
    const size_t b = mapping.find("[[coordinates]]", a + 1);
    if (a != std::string::npos && b != std::string::npos) mapping.erase(a, b - a);
    writeFile(f / "gait_mapping_no_knee.toml", mapping);
    // The built-in ExternalLoads file with its datafile made absolute (the
    // fixtures live elsewhere), then one defect per fixture.
    std::string plain = readFile(gait / "overground_17_ext_loads.xml");
    const size_t d = plain.find("<datafile>overground_17_grf.mot</datafile>");
    if (d != std::string::npos)
        plain.replace(d, 42, "<datafile>" + (gait / "overground_17_grf.mot").string() + "</datafile>");
    // A further entry first in <objects>.
    auto withEntry = [&](const std::string& entry) {
        std::string x = plain;
        const size_t o = x.find("<objects>");
        if (o != std::string::npos) x.insert(o + 9, "\n" + entry);
        return x;
    };
    // One occurrence of `from` (the first) replaced by `to`.
    auto withReplaced = [&](const std::string& from, const std::string& to) {
        std::string x = plain;
        const size_t at = x.find(from);
        if (at != std::string::npos) x.replace(at, from.size(), to);
        return x;
    };
    // A fourth entry, on the torso (FP1's columns): the feet keep their plates.
    writeFile(f / "gait_ext_loads_torso.xml",
              withEntry("<ExternalForce name=\"FP4\"><applied_to_body>torso</applied_to_body>"
                        "<force_identifier>ground_force_1_v</force_identifier>"
                        "<point_identifier>ground_force_1_p</point_identifier></ExternalForce>"));
    writeFile(f / "gait_ext_loads_twice.xml",
              withEntry("<ExternalForce name=\"FP2b\"><applied_to_body>calcn_r</applied_to_body>"
                        "<force_identifier>ground_force_2_v</force_identifier>"
                        "<point_identifier>ground_force_2_p</point_identifier></ExternalForce>"));
    writeFile(f / "gait_ext_loads_typo.xml", withReplaced("<point_expressed_in_body>ground</point_expressed_in_body>",
                                                          "<point_expresed_in_body>ground</point_expresed_in_body>"));
    writeFile(f / "gait_ext_loads_no_point.xml", withReplaced("<point_identifier>ground_force_2_p</point_identifier>",
                                                              "<point_identifier></point_identifier>"));
}

}  // namespace kneesim::test
