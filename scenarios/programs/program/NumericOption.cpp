#include "program/NumericOption.h"

#include "kneesim/DecimalNumber.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace kneesim::program {

namespace {
std::string bounds(double min, double max, bool lowOpen) {
    std::ostringstream o;
    o << (lowOpen ? "(" : "[") << min << ", " << max << "]";
    return o.str();
}
}  // namespace

std::string checkFiniteNumber(const std::string& text, double min, double max, bool lowOpen) {
    // Decimal notation only, the same rule as every reader (DecimalNumber.h).
    const DecimalNumber parsed = parseDecimal(text);
    if (parsed.problem == DecimalNumber::Problem::NotANumber) return "expected a number, got '" + text + "'";
    const double v = parsed.value;
    if (!parsed.ok() || !std::isfinite(v)) return "expected a finite number, got '" + text + "'";
    if (v < min || v > max || (lowOpen && v == min))
        return "expected a number in " + bounds(min, max, lowOpen) + ", got '" + text + "'";
    return {};
}

CLI::Validator FiniteRange(double min, double max) {
    return CLI::Validator([min, max](std::string& s) { return checkFiniteNumber(s, min, max); },
                          "FINITE in " + bounds(min, max, false), "FiniteRange");
}

CLI::Validator FinitePositive(double max) {
    return CLI::Validator([max](std::string& s) { return checkFiniteNumber(s, 0.0, max, /*lowOpen=*/true); },
                          "FINITE > 0", "FinitePositive");
}

CLI::Validator FiniteNonNegative(double max) {
    return CLI::Validator([max](std::string& s) { return checkFiniteNumber(s, 0.0, max); }, "FINITE >= 0",
                          "FiniteNonNegative");
}

CLI::Validator WholeNumberRange(int min, int max) {
    return CLI::Validator(
        [min, max](std::string& text) -> std::string {
            const DecimalNumber parsed = parseDecimal(text);
            const double v = parsed.value;
            if (!parsed.ok() || !std::isfinite(v) || v != std::floor(v) || v < min || v > max)
                return "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" +
                       text + "'";
            return {};
        },
        "WHOLE in [" + std::to_string(min) + ", " + std::to_string(max) + "]", "WholeNumberRange");
}

std::string exactNumberArgument(double value) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", value);
    return b;
}

}  // namespace kneesim::program
