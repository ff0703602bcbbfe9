// Report (KneeSim::scenarios core): one object rendered to summary.md and
// summary.json. Checked: significant-digit rounding against hand-worked
// values, the JSON keeping every digit (NaN as null), dotted keys nesting,
// tables as arrays of row objects with the same cells as the Markdown, paths
// shown relative to the repository or the results folder, nothing left
// half-written.
#include "kneesim/ModelFile.h"
#include "kneesim/Report.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;
using namespace kneesim;

TEST(Report, NumbersShowTheSignificantDigitsTheyResolve) {
    EXPECT_EQ(formatSignificant(0.0588951, 3), "0.0589");
    EXPECT_EQ(formatSignificant(1234.56, 3), "1235");
    EXPECT_EQ(formatSignificant(6.9712, 3), "6.97");
    EXPECT_EQ(formatSignificant(-0.000123456, 2), "-0.00012");
    EXPECT_EQ(formatSignificant(0.0, 3), "0");
    EXPECT_EQ(formatSignificant(-0.0001, 1), "-0.0001");
    EXPECT_EQ(formatSignificant(99.96, 3), "100.0");  // rounds up across a decade: one digit more, never fewer
    EXPECT_EQ(formatSignificant(std::numeric_limits<double>::quiet_NaN(), 3), "n/a");
    EXPECT_THROW(formatSignificant(1.0, 0), std::invalid_argument);
}

TEST(Report, MarkdownAndJsonCarryTheSameContent) {
    Report r;
    r.heading("A study").fact("peak_N", "Peak force", 5098.4321, "N", 4).fact("mode", "Mode", "constrained");
    r.fact("missing_s", "Missing", std::numeric_limits<double>::quiet_NaN(), "s");
    r.value("counts.windows", 110).value("counts.failed", false);
    r.table("rows", {{"name", "name", "", 3}, {"force_N", "force", "N", 3}},
            {{std::string("a"), 1.23456}, {std::string("b"), std::monostate{}}}, "Forces:");
    const std::string md = r.markdown();
    EXPECT_NE(md.find("# A study\n\n"), std::string::npos) << md;
    EXPECT_NE(md.find("Peak force: 5098 N  \n"), std::string::npos) << md;
    EXPECT_NE(md.find("Missing: n/a\n"), std::string::npos) << md;
    EXPECT_NE(md.find("| name | force (N) |\n|---|---|\n| a | 1.23 |\n| b | n/a |"), std::string::npos) << md;
    const nlohmann::json js = nlohmann::json::parse(r.json());
    EXPECT_DOUBLE_EQ(js["peak_N"].get<double>(), 5098.4321);  // every digit
    EXPECT_EQ(js["mode"], "constrained");
    EXPECT_TRUE(js["missing_s"].is_null());
    EXPECT_EQ(js["counts"]["windows"], 110);
    EXPECT_EQ(js["counts"]["failed"], false);
    ASSERT_EQ(js["rows"].size(), 2u);
    EXPECT_DOUBLE_EQ(js["rows"][0]["force_N"].get<double>(), 1.23456);
    EXPECT_TRUE(js["rows"][1]["force_N"].is_null());
    EXPECT_THROW(r.table("bad", {{"a", "a", "", 3}}, {{1.0, 2.0}}), std::invalid_argument);
}

TEST(Report, PathsAreShownRelativeToTheRepositoryOrTheResultsFolder) {
    const std::string knee = defaultModelDirectory() + "/knee/knee.toml";
    EXPECT_EQ(displayPath(knee, "/tmp/anywhere"), "models/knee/knee.toml");
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "report_paths";
    fs::create_directories(dir / "out");
    std::ofstream(dir / "trial.mot") << "x";
    EXPECT_EQ(displayPath((dir / "trial.mot").string(), (dir / "out").string()), "../trial.mot");
    Report r;
    r.pathFact("model", "Model", knee);
    EXPECT_NE(r.markdown("/tmp").find("Model: `models/knee/knee.toml`"), std::string::npos) << r.markdown("/tmp");
    EXPECT_EQ(nlohmann::json::parse(r.json())["model"], knee);  // readers get the path they can open
}

TEST(Report, WritesBothFilesIntoAnExistingFolderOnly) {
    const fs::path dir = fs::path(KNEESIM_TEST_TMP_DIR) / "report_write";
    fs::remove_all(dir);
    Report r;
    r.fact("x", "X", 1.0, "m");
    EXPECT_ANY_THROW(r.write(dir.string()));  // a vanished results folder is not recreated
    fs::create_directories(dir);
    r.write(dir.string());
    EXPECT_TRUE(fs::exists(dir / "summary.md"));
    EXPECT_TRUE(fs::exists(dir / "summary.json"));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}
