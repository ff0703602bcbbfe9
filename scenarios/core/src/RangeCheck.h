#pragma once
// Private helper of the studies: a configuration value checked against the
// range the study can run, before any work, whoever filled it in (a study
// file, a program's option, a Python keyword): the same bounds for every front
// end. InputError names the study, the field and the range.
#include "kneesim/InputError.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace kneesim::detail {

inline std::string rangeNumber(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

/// lo <= v <= hi (closed), and finite.
inline void requireInRange(double v, double lo, double hi, const std::string& study, const std::string& field,
                           const std::string& unit) {
    if (!std::isfinite(v) || v < lo || v > hi)
        throw InputError(study, field,
                         "got " + rangeNumber(v) + (unit.empty() ? "" : " " + unit) + ", expected a number in [" +
                             rangeNumber(lo) + ", " + rangeNumber(hi) + "]" + (unit.empty() ? "" : " " + unit));
}

/// 0 < v <= hi, and finite.
inline void requirePositiveUpTo(double v, double hi, const std::string& study, const std::string& field,
                                const std::string& unit) {
    if (!std::isfinite(v) || !(v > 0) || v > hi)
        throw InputError(study, field,
                         "got " + rangeNumber(v) + (unit.empty() ? "" : " " + unit) + ", expected a number in (0, " +
                             rangeNumber(hi) + "]" + (unit.empty() ? "" : " " + unit));
}

}  // namespace kneesim::detail
