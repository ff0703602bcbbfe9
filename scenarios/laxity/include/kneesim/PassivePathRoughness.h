#pragma once
// Sample-to-sample roughness of a curve sampled at equal steps (e.g. a passive
// flexion path's secondary kinematics every 0.5 deg of flexion): the largest
// residual |y_i - s_i| of the samples from their smooth trend s, where s_i is a
// local least-squares quadratic through the 2 halfWidth + 1 samples centred on i
// (a Savitzky-Golay smoother of order 2; near the ends the window is shifted
// inward, so every residual is from a full window). A smooth curve's residual
// falls as step^2 * |y'''| * window^2 (a quadratic reproduces it exactly up to
// the third derivative); a wiggle from sample to sample stays.
#include <vector>

namespace kneesim {

struct Roughness {
    double maxResidual = 0;  ///< same unit as the samples
    int atSample = -1;       ///< index of the largest residual (-1: too few samples)
};

/// Per sample, y_i - s_i (signed).
/// @throws std::invalid_argument if halfWidth < 2 or y has fewer than 2 halfWidth + 1 samples.
std::vector<double> trendResiduals(const std::vector<double>& y, int halfWidth);
/// The largest |trendResiduals|. Same throws.
Roughness measureRoughness(const std::vector<double>& y, int halfWidth);

/// y (sampled against x, which rises then may fall: the dynamic sweep samples
/// in time) linearly interpolated onto x = 0, step, 2 step, ... <= xmax over the
/// rising part of x only; stops where x turns or ends.
std::vector<double> resampleOnRisingBranch(const std::vector<double>& x, const std::vector<double>& y, double step,
                                           double xmax);

}  // namespace kneesim
