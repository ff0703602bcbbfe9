// The ACL-deficient knee's anterior laxity against a cadaver sectioning study
// (is the ACL-deficient tibia's anterior position in gait its laxity?).
// Published: Knee Surg Sports Traumatol Arthrosc 2020;28(4):1159-1168,
// doi:10.1007/s00167-019-05839-y, Table 1 (PMC7148266): anterior translation
// under a 90 N anterior force, n = 12, mean +- SD (mm), intact and "ACL cut".
// The Chapter 3 rig (models/studies/laxity.toml: 100 N, gravity off, ITB
// removed, from each knee's own neutral) with both ACL bundles removed must lie
// within the study's ACL-cut mean +- 2 SD (the spread of its 12 knees) at each
// of its angles the suite can run, and the increase over this model's intact
// knee within the study's increase +- 2 SD of the ACL-cut knees. Measured here
// (docs/results/laxity.md, "ACL-deficient knee"): 9.0 / 8.6 / 11.5 /
// 13.6 / 13.4 / 6.8 mm at 0 / 10 / 20 / 30 / 40 / 60 deg, inside 1 SD except at
// 10 deg (1.8 SD stiffer than the study).
#include "kneesim/LaxityProtocol.h"
#include "kneesim/LaxityStudy.h"
#include "kneesim/ModelFile.h"

#include <gtest/gtest.h>

#include <string>

using namespace kneesim;

namespace {

struct SectioningRow {
    double flexion_deg, intact_mm, aclCut_mm, aclCutSd_mm;
};
// Table 1 of the study above (intact and ACL-cut columns).
const SectioningRow kTable1[] = {
    {0, 4.0, 10.0, 2.9},  {10, 5.4, 12.4, 2.1}, {20, 5.9, 13.2, 2.2},
    {30, 6.0, 12.9, 2.5}, {40, 5.6, 11.8, 2.7}, {60, 4.7, 9.4, 2.7},
};

}  // namespace

TEST(AclDeficientLaxity, AnteriorTranslationIsWithinTheSectioningStudysSpread) {
    const LaxityStudy study = loadLaxityStudy(std::string(KNEESIM_MODEL_DIR) + "/studies/laxity.toml");
    const ModelSpec intactSpec = loadModelSpec(std::string(KNEESIM_MODEL_DIR) + "/knee/knee.toml");
    ModelSpec deficientSpec = intactSpec;
    removeLigament(deficientSpec, "aACL", "test");
    removeLigament(deficientSpec, "pACL", "test");
    LaxityRig intact(prepareLaxitySpec(intactSpec, study.conditions, "test"));
    LaxityRig deficient(prepareLaxitySpec(deficientSpec, study.conditions, "test"));
    for (const SectioningRow& row : kTable1) {
        const LoadCurve i = intact.runLoadTest(LaxityTest::AnteriorPosterior, row.flexion_deg, study.options);
        const LoadCurve d = deficient.runLoadTest(LaxityTest::AnteriorPosterior, row.flexion_deg, study.options);
        ASSERT_TRUE(i.ok) << row.flexion_deg << " deg: " << i.failure;
        ASSERT_TRUE(d.ok) << row.flexion_deg << " deg: " << d.failure;
        const double deficient_mm = d.peakDisplacement(+1), gain_mm = deficient_mm - i.peakDisplacement(+1);
        std::printf("%4.0f deg: ACL-deficient %.2f mm (study %.1f +- %.1f), gain %.2f mm (study %.1f)\n",
                    row.flexion_deg, deficient_mm, row.aclCut_mm, row.aclCutSd_mm, gain_mm,
                    row.aclCut_mm - row.intact_mm);
        EXPECT_NEAR(deficient_mm, row.aclCut_mm, 2 * row.aclCutSd_mm) << row.flexion_deg << " deg";
        EXPECT_NEAR(gain_mm, row.aclCut_mm - row.intact_mm, 2 * row.aclCutSd_mm) << row.flexion_deg << " deg";
    }
}
