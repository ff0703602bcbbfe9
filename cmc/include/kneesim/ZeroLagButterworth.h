#pragma once
// ZeroLagButterworth: the low-pass filter biomechanics uses for measured
// motions and loads (OpenSim's "lowpass_cutoff_frequency_for_coordinates", a
// 6 Hz cutoff being typical): a 4th-order Butterworth run forward and then
// backward over the samples ("filtfilt"), so the phase shifts cancel (zero
// lag) and the magnitudes multiply. The combined response is
//     |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^8),
// 1/2 (-6 dB) at the cutoff fc, falling as an 8th-order filter beyond it.
#include <vector>

namespace kneesim {

/// Filter uniformly sampled data. The ends are extended by odd reflection
/// (keeps value and slope continuous) and each pass starts in the steady state
/// of its first sample, so there is no start-up transient at constant input.
/// Throws std::invalid_argument unless 0 < cutoff_Hz < sampleRate_Hz / 2 and
/// there are at least 2 samples.
std::vector<double> lowPassZeroLag(const std::vector<double>& samples, double sampleRate_Hz, double cutoff_Hz);

}  // namespace kneesim
