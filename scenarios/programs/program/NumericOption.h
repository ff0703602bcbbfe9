#pragma once
// Validators for numeric command-line options. CLI11's own CLI::Range compares
// `value < min || value > max`, which is false for NaN, so `--duration nan`
// passed it. These accept only a finite number written in
// full (no trailing characters) inside the bounds; the message names what was
// expected, and CLI11 prefixes it with the option's name.
#include <CLI/CLI.hpp>

#include <limits>
#include <string>

namespace kneesim::program {

/// Finite and within [min, max].
CLI::Validator FiniteRange(double min, double max);

/// Finite and within (0, max].
CLI::Validator FinitePositive(double max = std::numeric_limits<double>::max());

/// Finite and within [0, max].
CLI::Validator FiniteNonNegative(double max = std::numeric_limits<double>::max());

/// A whole number within [min, max] (a count: --jobs, --steps): "abc" and
/// "2.5" get "expected a whole number in [min, max]", not CLI11's "not in range".
CLI::Validator WholeNumberRange(int min, int max);

/// A number as an option value a worker process reads back exactly (17
/// significant digits, "%.17g"): std::to_string's six decimals gave workers a
/// rounded --duration or --cycle-fraction, so a run with worker processes ended
/// at another time than the same run in one process.
std::string exactNumberArgument(double value);

/// The check behind the validators: "" if `text` is a finite number in the
/// bounds (lowOpen: min itself excluded), otherwise what is wrong.
std::string checkFiniteNumber(const std::string& text, double min, double max, bool lowOpen = false);

}  // namespace kneesim::program
