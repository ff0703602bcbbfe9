#pragma once
// DecimalNumber: how a text reads as a number, the one rule of kneesim's own
// readers (.sto/.mot and CSV tables, ExternalLoads values, --set values and the
// programs' numeric options; model and study files are TOML, read by toml++):
//   - decimal notation only: [+-]digits[.digits][(e|E)[+-]digits], or
//     [+-]nan / inf / infinity in any case (whether a non-finite value is
//     allowed is the reader's decision);
//   - no hexadecimal floats (strtod reads "0x1p4" as 16 and "0x10" as 16);
//   - spaces and tabs (and a carriage return) around the number are ignored
//     on both sides alike;
//   - a magnitude a double cannot hold is refused: 1e400 (overflow) and
//     1e-400 (which strtod would silently read as 0).
#include <string>

namespace kneesim {

struct DecimalNumber {
    enum class Problem { None, NotANumber, OutOfRange };
    double value = 0;
    Problem problem = Problem::NotANumber;
    bool ok() const { return problem == Problem::None; }
    /// "" when ok, else what was expected, for a message: e.g. "expected a
    /// decimal number, found '0x10'".
    std::string explain(const std::string& text) const;
};

DecimalNumber parseDecimal(const std::string& text);

}  // namespace kneesim
