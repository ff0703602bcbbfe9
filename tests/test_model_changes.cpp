// The one way to change a model (ModelOverride.h ModelChanges: --remove, then
// --set in order) and writing a changed model back as a variant file
// (ModelVariantFile.h): each checked against the model file's own numbers.
#include "kneesim/InputError.h"
#include "kneesim/ModelFile.h"
#include "kneesim/ModelOverride.h"
#include "kneesim/ModelVariantFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace fs = std::filesystem;
using namespace kneesim;

namespace {

const std::string kKnee = std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml";

fs::path tmpDir() {
    const fs::path d = fs::path(KNEESIM_TEST_TMP_DIR) / "model_changes";
    fs::create_directories(d);
    return d;
}

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST(ModelChanges, RemoveFirstThenOverridesInOrderRelativeToTheFilesValue) {
    const ModelSpec file = loadModelSpec(kKnee);
    const double k = file.findLigament("LCL")->params.stiffness_N;
    const double e = file.findLigament("pPCL")->params.referenceStrain;
    const ModelChanges c =
        parseModelChanges({"LCL.stiffness*=2", "LCL.stiffness+=100", "pPCL.reference_strain+=0.01"}, {"aCM"});
    const ModelSpec changed = loadChangedModel(kKnee, nullptr, c, "test");
    EXPECT_EQ(changed.findLigament("aCM"), nullptr);
    EXPECT_EQ(changed.ligaments.size(), file.ligaments.size() - 1);
    EXPECT_DOUBLE_EQ(changed.findLigament("LCL")->params.stiffness_N, 2 * k + 100);  // in order
    EXPECT_DOUBLE_EQ(changed.findLigament("pPCL")->params.referenceStrain, e + 0.01);
    EXPECT_EQ(c.notes(), (std::vector<std::string>{"removed aCM", "set LCL.stiffness*=2", "set LCL.stiffness+=100",
                                                   "set pPCL.reference_strain+=0.01"}));
    // A worker process gets the same changes as its options.
    EXPECT_EQ(c.arguments(), (std::vector<std::string>{"--remove", "aCM", "--set", "LCL.stiffness*=2", "--set",
                                                       "LCL.stiffness+=100", "--set", "pPCL.reference_strain+=0.01"}));
}

TEST(ModelChanges, AnInMemoryModelIsUsedInsteadOfTheFile) {
    auto spec = std::make_shared<ModelSpec>(loadModelSpec(kKnee));
    setLigamentParameter(*spec, "LCL", "stiffness", 1234, "test");
    const ModelSpec run = loadChangedModel(kKnee, spec, parseModelChanges({"LCL.stiffness*=2"}, {}), "test");
    EXPECT_DOUBLE_EQ(run.findLigament("LCL")->params.stiffness_N, 2468);
}

TEST(ModelChanges, BadChangesNameTheOptionAndTheBundle) {
    EXPECT_THROW(parseModelChanges({"LCL"}, {}), InputError);
    EXPECT_THROW(parseModelChanges({}, {""}), InputError);
    try {
        loadChangedModel(kKnee, nullptr, parseModelChanges({}, {"NOPE"}), "--remove");
        ADD_FAILURE() << "an unknown bundle was removed";
    } catch (const InputError& err) {
        EXPECT_NE(std::string(err.what()).find("unknown ligament bundle 'NOPE'"), std::string::npos) << err.what();
    }
    try {
        parseModelChanges({"LCL.stiffness*=x"}, {});
        ADD_FAILURE() << "a non-number was taken";
    } catch (const InputError& err) {
        EXPECT_NE(std::string(err.what()).find("--set"), std::string::npos) << err.what();
    }
}

TEST(ModelVariantFile, AChangedModelWritesAsAVariantThatReadsBackTheSameNumbers) {
    ModelSpec spec = loadModelSpec(kKnee);
    removeLigament(spec, "aCM", "test");
    setLigamentParameter(spec, "LCL", "stiffness", 1.0 / 3.0 * 1e4, "test");  // not exact in decimal
    setLigamentParameter(spec, "pPCL", "toe_region_strain", 0.07, "test");
    setLigamentParameter(spec, "iMCL", "damping", 3.25, "test");
    const fs::path path = tmpDir() / "variant.toml";
    writeModelVariant(spec, path.string());
    const std::string text = readText(path);
    EXPECT_NE(text.find("remove_ligaments = [\"aCM\"]"), std::string::npos) << text;
    EXPECT_NE(text.find("[ligament_overrides.\"LCL\"]"), std::string::npos) << text;
    EXPECT_EQ(text.find("[ligament_overrides.\"aACL\"]"), std::string::npos) << "an unchanged bundle written\n" << text;
    const ModelSpec back = loadModelSpec(path.string());
    ASSERT_EQ(back.ligaments.size(), spec.ligaments.size());
    for (const LigamentSpec& l : spec.ligaments) {
        const LigamentSpec* r = back.findLigament(l.name);
        ASSERT_NE(r, nullptr) << l.name;
        EXPECT_EQ(r->params.stiffness_N, l.params.stiffness_N) << l.name;  // bit for bit
        EXPECT_EQ(r->params.referenceStrain, l.params.referenceStrain) << l.name;
        EXPECT_EQ(r->params.transitionStrain_eps1, l.params.transitionStrain_eps1) << l.name;
        EXPECT_EQ(r->params.damping_Ns_per_m, l.params.damping_Ns_per_m) << l.name;
    }
    EXPECT_EQ(back.muscles.size(), spec.muscles.size());
}

TEST(ModelVariantFile, AChangeAVariantCannotCarryIsRefusedAndNoFileIsLeft) {
    ModelSpec spec = loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/lower_limb/lower_limb.toml");
    ASSERT_FALSE(spec.muscles.empty());
    spec.muscles.pop_back();  // not a ligament change: a variant would silently bring it back
    const fs::path path = tmpDir() / "refused.toml";
    fs::remove(path);
    try {
        writeModelVariant(spec, path.string());
        ADD_FAILURE() << "a muscle change was written as a ligament variant";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("muscles"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path));
}

TEST(ModelChanges, AResultsFoldersRecordedChangesReadBackForAReplay) {
    const fs::path dir = tmpDir() / "recorded";
    fs::create_directories(dir);
    const fs::path summary = dir / "summary.json";
    std::ofstream(summary)
        << R"({"model": "x.toml", "model_changes": {"remove": ["aCM"], "set": ["LCL.stiffness*=2"]}})";
    const ModelChanges c = readRecordedModelChanges(summary.string());
    EXPECT_EQ(c.notes(), (std::vector<std::string>{"removed aCM", "set LCL.stiffness*=2"}));
    std::ofstream(summary) << R"({"model": "x.toml"})";  // a run without changes, or written before they were recorded
    EXPECT_TRUE(readRecordedModelChanges(summary.string()).empty());
    std::ofstream(summary) << R"({"model": "x.toml", "model_changes": {"set": [3]}})";
    try {
        readRecordedModelChanges(summary.string());
        ADD_FAILURE() << "a number taken as an override";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("model_changes.set"), std::string::npos) << e.what();
    }
}
