// OpenSim ExternalLoads .xml reader: the measured trial's own file (every
// field, OpenSim's defaults, the datafile resolved beside it), its in-repo copy
// byte-identical to the reference, and located errors for malformed files.
#include "kneesim/ExternalLoadsFile.h"
#include "kneesim/InputError.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <fstream>
#include <sstream>

using namespace kneesim;
namespace fs = std::filesystem;

namespace {
const fs::path kTrialXml = fs::path(KNEESIM_MODEL_DIR) / "gait" / "overground_17_ext_loads.xml";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The InputError a parse throws; fails the test if none is thrown.
InputError parseError(const std::string& text) {
    try {
        parseExternalLoads(text, "/data/bad_ext_loads.xml");
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return InputError("", "", "");
}

std::string wrap(const std::string& forces, const std::string& tail = "") {
    return "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n<ExternalLoads>\n<objects>\n" + forces +
           "</objects>\n" + tail + "</ExternalLoads>\n</OpenSimDocument>\n";
}
}  // namespace

TEST(ExternalLoadsFile, ReadsTheMeasuredTrialsFile) {
    const ExternalLoadsFile f = readExternalLoadsFile(kTrialXml.string());
    ASSERT_EQ(f.forces.size(), 3u);
    const char* bodies[3] = {"calcn_l", "calcn_r", "calcn_l"};
    for (int i = 0; i < 3; ++i) {
        const ExternalForceEntry& e = f.forces[i];
        const std::string n = std::to_string(i + 1);
        EXPECT_EQ(e.name, "FP" + n);
        EXPECT_EQ(e.appliedToBody, bodies[i]);
        EXPECT_EQ(e.forceExpressedInBody, "ground");
        EXPECT_EQ(e.pointExpressedInBody, "ground");
        EXPECT_EQ(e.forceIdentifier, "ground_force_" + n + "_v");
        EXPECT_EQ(e.pointIdentifier, "ground_force_" + n + "_p");
        EXPECT_EQ(e.torqueIdentifier, "ground_torque_" + n + "_");
        EXPECT_EQ(e.forceColumn("y"), "ground_force_" + n + "_vy");
        EXPECT_TRUE(e.dataSourceName.empty());
    }
    // Lines of the <ExternalForce> elements in the file (counted by hand).
    EXPECT_EQ(f.forces[0].line, 5);
    EXPECT_EQ(f.forces[1].line, 19);
    EXPECT_EQ(f.forces[2].line, 33);
    EXPECT_EQ(f.datafile, "overground_17_grf.mot");
    EXPECT_EQ(fs::path(f.datafilePath()), (kTrialXml.parent_path() / "overground_17_grf.mot").lexically_normal());
    EXPECT_TRUE(fs::exists(f.datafilePath()));
    EXPECT_TRUE(f.modelKinematicsFile.empty());  // <external_loads_model_kinematics_file />
    ASSERT_TRUE(f.lowpassCutoffForLoadKinematics_Hz.has_value());
    EXPECT_EQ(*f.lowpassCutoffForLoadKinematics_Hz, -1.0);
    const auto right = f.forcesOnBody("calcn_r");
    ASSERT_EQ(right.size(), 1u);
    EXPECT_EQ(right[0]->name, "FP2");
    EXPECT_EQ(f.forcesOnBody("calcn_l").size(), 2u);
    EXPECT_TRUE(f.forcesOnBody("calcaneus").empty());
}

TEST(ExternalLoadsFile, InRepoCopyIsTheReferenceUnchanged) {
    const fs::path ref = fs::path(KNEESIM_REFERENCE_DIR) / "gait_overground_17";
    if (!fs::exists(ref)) GTEST_SKIP() << "reference data absent (" << ref << ")";
    for (const char* f : {"overground_17_ext_loads.xml", "overground_17_grf.mot", "overground_17_ik.mot"})
        EXPECT_EQ(slurp(ref / f), slurp(fs::path(KNEESIM_MODEL_DIR) / "gait" / f)) << f << " differs";
}

TEST(ExternalLoadsFile, OpenSimDefaultsAndOptionalFields) {
    // No expressed-in bodies (OpenSim: ground), no point or torque, a data
    // source name, a kinematics file and a cutoff; root <ExternalLoads>
    // without <OpenSimDocument> (older files); whitespace around values.
    const std::string text =
        "<ExternalLoads name=\"loads\"><objects>\n"
        "<ExternalForce name=\"rig\">\n"
        "  <applied_to_body> tibia </applied_to_body>\n"
        "  <force_identifier>actuator_</force_identifier>\n"
        "  <data_source_name>rig.sto</data_source_name>\n"
        "</ExternalForce></objects>\n"
        "<datafile>/abs/rig.sto</datafile>\n"
        "<external_loads_model_kinematics_file>ik.mot</external_loads_model_kinematics_file>\n"
        "<lowpass_cutoff_frequency_for_load_kinematics> 6 </lowpass_cutoff_frequency_for_load_kinematics>\n"
        "</ExternalLoads>";
    const ExternalLoadsFile f = parseExternalLoads(text, "/data/trial/loads.xml");
    ASSERT_EQ(f.forces.size(), 1u);
    const ExternalForceEntry& e = f.forces[0];
    EXPECT_EQ(e.appliedToBody, "tibia");
    EXPECT_EQ(e.forceExpressedInBody, "ground");
    EXPECT_EQ(e.pointExpressedInBody, "ground");
    EXPECT_TRUE(e.pointIdentifier.empty());
    EXPECT_TRUE(e.torqueIdentifier.empty());
    EXPECT_EQ(e.dataSourceName, "rig.sto");
    EXPECT_EQ(e.line, 2);
    EXPECT_EQ(f.datafilePath(), "/abs/rig.sto");
    EXPECT_EQ(f.modelKinematicsFile, "ik.mot");
    EXPECT_EQ(*f.lowpassCutoffForLoadKinematics_Hz, 6.0);
    // Absent elements: no datafile, no cutoff.
    const ExternalLoadsFile g = parseExternalLoads(wrap(""), "x.xml");
    EXPECT_TRUE(g.forces.empty());
    EXPECT_TRUE(g.datafilePath().empty());
    EXPECT_FALSE(g.lowpassCutoffForLoadKinematics_Hz.has_value());
}

TEST(ExternalLoadsFile, MalformedFilesAreLocatedErrors) {
    const std::string ok =
        "<ExternalForce name=\"FP1\"><applied_to_body>calcn_r</applied_to_body>"
        "<force_identifier>f1_v</force_identifier></ExternalForce>\n";
    {
        const InputError e = parseError("this is not XML <ExternalLoads");
        EXPECT_EQ(e.file(), "/data/bad_ext_loads.xml");
        EXPECT_NE(e.problem().find("not an XML document"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError("<OpenSimDocument>\n<Model/>\n</OpenSimDocument>");
        EXPECT_NE(e.problem().find("no <ExternalLoads>"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError(
            wrap(ok + "<ExternalForce name=\"FP2\">\n<force_identifier>f2_v</force_identifier></ExternalForce>\n"));
        EXPECT_EQ(e.location(), "line 6: ExternalForce 'FP2'") << e.what();
        EXPECT_NE(e.problem().find("applied_to_body"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError(
            wrap(ok + "<ExternalForce name=\"FP2\"><applied_to_body>calcn_l</applied_to_body></ExternalForce>\n"));
        EXPECT_EQ(e.location(), "line 6: ExternalForce 'FP2'") << e.what();
        EXPECT_NE(e.problem().find("force_identifier"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError(wrap(ok + ok));
        EXPECT_EQ(e.location(), "line 6: ExternalForce 'FP1'") << e.what();
        EXPECT_NE(e.problem().find("first is at line 5"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError(wrap("<ExternalForce><applied_to_body>a</applied_to_body></ExternalForce>\n"));
        EXPECT_NE(e.problem().find("without a name"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError(wrap(ok,
                                             "<lowpass_cutoff_frequency_for_load_kinematics>six"
                                             "</lowpass_cutoff_frequency_for_load_kinematics>\n"));
        EXPECT_NE(e.location().find("lowpass_cutoff_frequency_for_load_kinematics"), std::string::npos) << e.what();
        EXPECT_NE(e.problem().find("'six'"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError("<OpenSimDocument><ExternalLoads/><ExternalLoads/></OpenSimDocument>");
        EXPECT_NE(e.problem().find("second <ExternalLoads>"), std::string::npos) << e.what();
    }
    {
        const InputError e = parseError("<ExternalLoads>" + ok + "</ExternalLoads>");
        EXPECT_NE(e.problem().find("inside <objects>"), std::string::npos) << e.what();
    }
    try {
        readExternalLoadsFile("/nonexistent/loads.xml");
        ADD_FAILURE() << "no error for a missing file";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "/nonexistent/loads.xml");
    }
}

TEST(ExternalLoadsFile, AMisspeltPropertyOrAPlateReadTwiceIsRefused) {
    // A misspelt property was ignored and its default (ground) taken; two
    // entries reading the same columns onto one foot applied that GRF twice.
    const std::string fp1 =
        "<ExternalForce name=\"FP1\"><applied_to_body>calcn_r</applied_to_body>"
        "<force_identifier>f1_v</force_identifier><point_identifier>f1_p</point_identifier></ExternalForce>\n";
    {
        const InputError e =
            parseError(wrap("<ExternalForce name=\"FP1\">\n<applied_to_body>calcn_r</applied_to_body>\n"
                            "<point_expresed_in_body>calcn_r</point_expresed_in_body>\n"
                            "<force_identifier>f1_v</force_identifier></ExternalForce>\n"));
        EXPECT_EQ(e.location(), "line 7: <point_expresed_in_body>") << e.what();
        EXPECT_NE(e.problem().find("not a property of ExternalForce 'FP1'"), std::string::npos) << e.what();
    }
    {
        const std::string again =
            "<ExternalForce name=\"FP1_copy\"><applied_to_body>calcn_r</applied_to_body>"
            "<force_identifier>f1_v</force_identifier><point_identifier>f1_p</point_identifier></ExternalForce>\n";
        const InputError e = parseError(wrap(fp1 + again));
        EXPECT_EQ(e.location(), "line 6: ExternalForce 'FP1_copy'") << e.what();
        EXPECT_NE(e.problem().find("a second time (ExternalForce 'FP1' at line 5"), std::string::npos) << e.what();
    }
    // The same columns on the other foot, and comments, stay allowed.
    const std::string left =
        "<ExternalForce name=\"FP2\"><!-- the left foot --><applied_to_body>calcn_l</applied_to_body>"
        "<force_identifier>f1_v</force_identifier><appliesForce>true</appliesForce></ExternalForce>\n";
    EXPECT_EQ(parseExternalLoads(wrap(fp1 + left), "x.xml").forces.size(), 2u);
}

TEST(ExternalLoadsFile, LineNumbersOfALargeFileAreThoseOfTheText) {
    // Every entry's line from the one line index (linear in the file's size).
    std::string forces;
    for (int i = 0; i < 3000; ++i)
        forces += "<ExternalForce name=\"F" + std::to_string(i) + "\">\n<applied_to_body>b" + std::to_string(i) +
                  "</applied_to_body>\n<force_identifier>f_v</force_identifier>\n</ExternalForce>\n";
    const ExternalLoadsFile f = parseExternalLoads(wrap(forces), "big.xml");
    ASSERT_EQ(f.forces.size(), 3000u);
    for (int i : {0, 1, 1234, 2999}) EXPECT_EQ(f.forces[size_t(i)].line, 5 + 4 * i) << i;
}

// The text entry point never fails other than with an InputError, whatever
// the bytes: every truncation of the real file, and byte flips with a fixed
// seed (a deterministic stand-in for a fuzzer run).
TEST(ExternalLoadsFile, ArbitraryTextGivesAnInputErrorOrAResult) {
    const std::string real = slurp(kTrialXml);
    int parsed = 0, rejected = 0;
    auto attempt = [&](const std::string& text) {
        try {
            parseExternalLoads(text, "fuzz.xml");
            ++parsed;
        } catch (const InputError&) {
            ++rejected;
        }  // anything else escapes and fails the test
    };
    for (std::size_t n = 0; n <= real.size(); n += 7) attempt(real.substr(0, n));
    std::mt19937 rng(12);
    std::uniform_int_distribution<std::size_t> at(0, real.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int k = 0; k < 2000; ++k) {
        std::string t = real;
        for (int j = 0; j < 1 + k % 4; ++j) t[at(rng)] = char(byte(rng));
        attempt(t);
    }
    std::printf("%d parsed, %d rejected with an InputError\n", parsed, rejected);
    EXPECT_GT(parsed, 0);
    EXPECT_GT(rejected, 0);
}
