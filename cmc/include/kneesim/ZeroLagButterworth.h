#pragma once
// ZeroLagButterworth: a low-pass filter for measured motions and loads (a
// 6 Hz cutoff is typical for gait kinematics): a 4th-order Butterworth run
// forward and then backward over the samples ("filtfilt"), so the phase shifts
// cancel (zero lag) and the magnitudes multiply. The combined response is
//     |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^8),
// 1/2 (-6 dB) at the cutoff fc, falling as an 8th-order filter beyond it.
// Not OpenSim's own: its lowpass_cutoff_frequency_for_coordinates runs a
// 3rd-order Butterworth forward and backward (also -6 dB at the cutoff, a
// gentler roll-off), so results differ slightly above the cutoff. Nor the
// "4th-order zero-lag" of some biomechanics texts (a 2nd-order filter run
// twice): here the 4th order is that of each pass.
#include <vector>

namespace kneesim {

/// Filter uniformly sampled data. The ends are extended by odd reflection
/// (keeps value and slope continuous) and each pass starts in the steady state
/// of its first sample, so there is no start-up transient at constant input.
/// Throws std::invalid_argument unless 0 < cutoff_Hz < sampleRate_Hz / 2 and
/// there are at least 2 samples.
std::vector<double> lowPassZeroLag(const std::vector<double>& samples, double sampleRate_Hz, double cutoff_Hz);

}  // namespace kneesim
