// DecimalNumber (knee_plugin): the one rule by which kneesim's readers take a
// text as a number, against values worked out by hand.
#include "kneesim/DecimalNumber.h"

#include <gtest/gtest.h>

#include <cmath>

using kneesim::DecimalNumber;
using kneesim::parseDecimal;

TEST(DecimalNumber, DecimalNotationReadsAsWritten) {
    EXPECT_EQ(parseDecimal("2.5").value, 2.5);
    EXPECT_EQ(parseDecimal("-0.125e1").value, -1.25);
    EXPECT_EQ(parseDecimal("+3").value, 3.0);
    EXPECT_EQ(parseDecimal(".5").value, 0.5);
    EXPECT_EQ(parseDecimal("5.").value, 5.0);
    EXPECT_EQ(parseDecimal("1E-3").value, 1e-3);
    EXPECT_EQ(parseDecimal(" \t7.25\r ").value, 7.25);  // blanks on both sides alike
    EXPECT_TRUE(parseDecimal("0").ok());
    EXPECT_TRUE(parseDecimal("1e-300").ok());
}

TEST(DecimalNumber, NonFiniteWordsAreValuesTheReaderJudges) {
    EXPECT_TRUE(std::isnan(parseDecimal("nan").value));
    EXPECT_TRUE(std::isnan(parseDecimal("NaN").value));
    EXPECT_EQ(parseDecimal("-Infinity").value, -HUGE_VAL);
    EXPECT_EQ(parseDecimal("inf").value, HUGE_VAL);
}

TEST(DecimalNumber, HexFloatsJunkAndOutOfRangeMagnitudesAreRefused) {
    for (const char* bad : {"0x10", "0x1p4", "1,5", "1.5.2", "e5", "1e", "1e+", "--1", "", " ", "12abc", "1 2"})
        EXPECT_EQ(parseDecimal(bad).problem, DecimalNumber::Problem::NotANumber) << "'" << bad << "'";
    for (const char* huge : {"1e400", "-1e400", "1e-400", "1e-310"})
        EXPECT_EQ(parseDecimal(huge).problem, DecimalNumber::Problem::OutOfRange) << huge;
    EXPECT_NE(parseDecimal("0x10").explain("0x10").find("decimal"), std::string::npos);
}
