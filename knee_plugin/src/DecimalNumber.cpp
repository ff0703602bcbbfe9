#include "kneesim/DecimalNumber.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace kneesim {

namespace {

bool isBlank(char c) {
    return c == ' ' || c == '\t' || c == '\r';
}

bool equalsIgnoringCase(const std::string& a, const char* b) {
    size_t i = 0;
    for (; i < a.size() && b[i]; ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
    return i == a.size() && !b[i];
}

// [+-]digits[.digits][(e|E)[+-]digits] with at least one mantissa digit.
bool isDecimalSyntax(const std::string& s) {
    size_t i = 0, n = s.size();
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    size_t digits = 0;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    if (i < n && s[i] == '.') {
        ++i;
        while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
        size_t exponentDigits = 0;
        while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exponentDigits;
        if (exponentDigits == 0) return false;
    }
    return i == n;
}

}  // namespace

DecimalNumber parseDecimal(const std::string& text) {
    size_t b = 0, e = text.size();
    while (b < e && isBlank(text[b])) ++b;
    while (e > b && isBlank(text[e - 1])) --e;
    const std::string s = text.substr(b, e - b);
    DecimalNumber out;
    const std::string unsignedPart = !s.empty() && (s[0] == '+' || s[0] == '-') ? s.substr(1) : s;
    if (equalsIgnoringCase(unsignedPart, "nan") || equalsIgnoringCase(unsignedPart, "inf") ||
        equalsIgnoringCase(unsignedPart, "infinity")) {
        const bool negative = !s.empty() && s[0] == '-';
        out.value = equalsIgnoringCase(unsignedPart, "nan") ? std::nan("") : (negative ? -HUGE_VAL : HUGE_VAL);
        out.problem = DecimalNumber::Problem::None;
        return out;
    }
    if (!isDecimalSyntax(s)) return out;
    errno = 0;
    out.value = std::strtod(s.c_str(), nullptr);
    // ERANGE: overflow (HUGE_VAL) or underflow (0 or a subnormal): not the number written.
    out.problem = errno == ERANGE ? DecimalNumber::Problem::OutOfRange : DecimalNumber::Problem::None;
    return out;
}

std::string DecimalNumber::explain(const std::string& text) const {
    switch (problem) {
        case Problem::None:
            return "";
        case Problem::OutOfRange:
            return "'" + text + "' is beyond the range of a double (about 1e-308 to 1e308)";
        default:
            return "expected a decimal number, found '" + text + "'";
    }
}

}  // namespace kneesim
