#include "kneesim/LoadingSensitivity.h"

#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace kneesim {

namespace fs = std::filesystem;

std::vector<SweepCase> loadingSensitivityCases(const LoadingStudy& study) {
    std::vector<SweepCase> cases;
    char inc[64], fac[64];
    std::snprintf(inc, sizeof inc, "%.17g", study.sensitivity.referenceStrainIncrease);
    std::snprintf(fac, sizeof fac, "%.17g", study.sensitivity.stiffnessFactor);
    for (const LoadingCondition& c : study.conditions) {
        cases.push_back({c.name + ".nominal", {}, c.name});
        for (const std::string& b : study.sensitivity.bundles) {
            cases.push_back({c.name + "." + b + ".reference_strain", {b + ".reference_strain+=" + inc}, c.name});
            cases.push_back({c.name + "." + b + ".stiffness", {b + ".stiffness*=" + fac}, c.name});
        }
    }
    return cases;
}

void checkSweepCasesAgainstModel(const LoadingStudy& study, const std::vector<SweepCase>& cases) {
    const ModelSpec spec = loadModelSpec(study.flexion.modelFile);
    for (const SweepCase& c : cases) {
        std::vector<ModelOverride> o;
        for (const std::string& t : c.modelOverrides) o.push_back(parseModelOverride(t, study.studyFile));
        ModelSpec copy = spec;
        applyModelOverrides(copy, o, study.studyFile + ": sweep case " + c.id);
        study.condition(c.configuration);
    }
}

namespace {

bool readPostures(const fs::path& summary, double out[2][3]) {
    std::ifstream in(summary);
    if (!in) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        if (!j.value("analysed", false)) return false;
        const char* postures[2] = {"extended", "flexed"};
        const char* fields[3] = {"anterior_tibia_mm", "internal_rotation_deg", "superior_patella_mm"};
        for (int p = 0; p < 2; ++p)
            for (int f = 0; f < 3; ++f) {
                const nlohmann::json& v = j.at(postures[p]).at(fields[f]);  // null: no sample in the band
                out[p][f] = v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
            }
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace

std::vector<LoadingSensitivityRow> loadingSensitivityTable(const LoadingStudy& study, const SweepSummary& sweep,
                                                           const fs::path& folder) {
    std::map<std::string, std::string> status;
    for (const SweepCaseRecord& r : sweep.records) status[r.sweepCase.id] = r.status;
    auto ok = [&](const std::string& id) { return status[id] == "done" || status[id] == "resumed"; };
    std::vector<LoadingSensitivityRow> rows;
    for (const LoadingCondition& c : study.conditions) {
        double nominal[2][3];
        const std::string nid = c.name + ".nominal";
        const bool haveNominal = ok(nid) && readPostures(folder / "cases" / nid / "summary.json", nominal);
        for (const std::string& b : study.sensitivity.bundles)
            for (const char* p : {"reference_strain", "stiffness"}) {
                LoadingSensitivityRow r;
                r.condition = c.name;
                r.bundle = b;
                r.perturbation = p;
                r.caseId = c.name + "." + b + "." + p;
                double v[2][3];
                r.available =
                    haveNominal && ok(r.caseId) && readPostures(folder / "cases" / r.caseId / "summary.json", v);
                if (r.available)
                    for (int i = 0; i < 2; ++i)
                        for (int k = 0; k < 3; ++k) r.change[i][k] = v[i][k] - nominal[i][k];
                rows.push_back(r);
            }
    }
    return rows;
}

void writeLoadingSensitivity(const LoadingStudy& study, const std::vector<LoadingSensitivityRow>& rows,
                             const SweepSummary& sweep, int jobs, const fs::path& dir) {
    const char* names[3] = {"anterior_tibia_mm", "internal_rotation_deg", "superior_patella_mm"};
    const char* postures[2] = {"extended", "flexed"};
    std::ostringstream csv, md;
    csv << "condition,bundle,perturbation,available";
    for (const char* p : postures)
        for (const char* n : names) csv << "," << p << "_" << n;
    csv << "\n";
    md << "# Ligament sensitivity (seed Figure 39): perturbed minus nominal\n\n"
       << "Study: `" << study.studyFile << "`; reference strain +" << study.sensitivity.referenceStrainIncrease
       << ", stiffness x" << study.sensitivity.stiffnessFactor << "; extended " << study.analysis.extendedBand_deg[0]
       << "-" << study.analysis.extendedBand_deg[1] << " deg, flexed " << study.analysis.flexedBand_deg[0] << "-"
       << study.analysis.flexedBand_deg[1] << " deg.  \nSweep: " << sweep.records.size() << " cases, " << sweep.done
       << " run, " << sweep.resumed << " resumed, " << sweep.failed << " failed, " << sweep.notRun << " not run; wall "
       << std::lround(sweep.wall_s) << " s with " << jobs << " worker(s), "
       << std::lround(10 * sweepCasesPerMinute(sweep)) / 10.0 << " cases run per minute.\n\n"
       << "| condition | bundle | perturbation | ext. anterior (mm) | ext. internal rot. (deg) | ext. sup. patella "
          "(mm) "
          "| flex. anterior (mm) | flex. internal rot. (deg) | flex. sup. patella (mm) |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    nlohmann::json js = nlohmann::json::array();
    for (const LoadingSensitivityRow& r : rows) {
        csv << r.condition << "," << r.bundle << "," << r.perturbation << "," << (r.available ? 1 : 0);
        md << "| " << r.condition << " | " << r.bundle << " | " << r.perturbation;
        nlohmann::json j = {{"case", r.caseId},
                            {"condition", r.condition},
                            {"bundle", r.bundle},
                            {"perturbation", r.perturbation},
                            {"available", r.available}};
        for (int p = 0; p < 2; ++p)
            for (int k = 0; k < 3; ++k) {
                char b[32];
                const bool value = r.available && std::isfinite(r.change[p][k]);
                std::snprintf(b, sizeof b, "%.3f", r.change[p][k]);
                csv << "," << (value ? b : "nan");
                md << " | " << (value ? b : "n/a");
                j[std::string(postures[p]) + "_" + names[k]] =
                    value ? nlohmann::json(r.change[p][k]) : nlohmann::json(nullptr);
            }
        csv << "\n";
        md << " |\n";
        js.push_back(j);
    }
    writeTextFileAtomically((dir / "sensitivity.csv").string(), csv.str());
    writeTextFileAtomically((dir / "sensitivity.md").string(), md.str());
    nlohmann::json top = {{"study", study.studyFile},      {"jobs", jobs},
                          {"wall_s", sweep.wall_s},        {"cases_run_per_minute", sweepCasesPerMinute(sweep)},
                          {"cases", sweep.records.size()}, {"done", sweep.done},
                          {"resumed", sweep.resumed},      {"failed", sweep.failed},
                          {"not_run", sweep.notRun},       {"rows", js}};
    writeTextFileAtomically((dir / "sensitivity.json").string(), top.dump(2) + "\n");
}

}  // namespace kneesim
