// The numeric option validators: CLI11's Range lets NaN through (NaN < min
// and NaN > max are both false); these must not, nor infinities, overflow,
// trailing text or values out of range.
#include "program/NumericOption.h"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace kneesim::program;

TEST(NumericOption, NaNAndInfinitiesAreRefusedWhereCLI11sRangeAcceptsNaN) {
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400", "-1e400"}) {
        const std::string why = checkFiniteNumber(bad, -1e300, 1e300);
        EXPECT_NE(why.find("finite"), std::string::npos) << bad << ": " << why;
    }
    // The gap this closes: CLI11's own validator passes NaN.
    std::string nan = "nan";
    EXPECT_EQ(CLI::Range(0.01, 600.0)(nan), "");
    EXPECT_NE(FiniteRange(0.01, 600.0)(nan), "");
}

TEST(NumericOption, TextThatIsNotExactlyANumberIsRefused) {
    for (const char* bad : {"", " ", "abc", "1x", "1.5 s", "--3"})
        EXPECT_NE(checkFiniteNumber(bad, -10, 10).find("expected a number"), std::string::npos) << bad;
}

TEST(NumericOption, BoundsAreInclusiveAndPositiveExcludesZero) {
    EXPECT_EQ(checkFiniteNumber("0.01", 0.01, 600), "");
    EXPECT_EQ(checkFiniteNumber("600", 0.01, 600), "");
    EXPECT_NE(checkFiniteNumber("600.0001", 0.01, 600), "");
    EXPECT_NE(checkFiniteNumber("0.0099", 0.01, 600), "");
    EXPECT_NE(checkFiniteNumber("-1", 0.01, 600).find("[0.01, 600]"), std::string::npos);
    std::string zero = "0", neg = "-1", tiny = "1e-300", big = "2e3";
    EXPECT_NE(FinitePositive()(zero), "");
    EXPECT_NE(FinitePositive()(neg), "");
    EXPECT_EQ(FinitePositive()(tiny), "");
    EXPECT_NE(FinitePositive(1e3)(big), "");
    EXPECT_EQ(FiniteNonNegative()(zero), "");
    EXPECT_NE(FiniteNonNegative()(neg), "");
}

TEST(NumericOption, ACommandLineWithNaNFailsToParseNamingTheOption) {
    CLI::App app;
    double duration_s = 4;
    app.add_option("--duration", duration_s)->check(FiniteRange(0.01, 600));
    const char* argv[] = {"prog", "--duration", "nan"};
    try {
        app.parse(3, const_cast<char**>(argv));
        FAIL() << "parsed";
    } catch (const CLI::ValidationError& e) {
        EXPECT_NE(std::string(e.what()).find("--duration"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
    }
    EXPECT_EQ(duration_s, 4);  // untouched
}

TEST(NumericOption, AWorkersOptionValueReadsBackExactly) {
    // The gait and loading parents pass --duration / --cycle-fraction to their
    // workers as text: it must parse back to the same double, and pass the
    // option's own check (std::to_string gave 0.333333 for 1/3).
    for (double v : {1.0 / 3.0, 0.1, 0.7123456789012345, 1e-2, 600.0, 2.0 / 3.0 * 1e-3}) {
        const std::string text = exactNumberArgument(v);
        EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
        EXPECT_EQ(checkFiniteNumber(text, 0, 1e3), "") << text;
    }
    EXPECT_EQ(exactNumberArgument(0.25), "0.25");  // no trailing digits where none are needed
}
