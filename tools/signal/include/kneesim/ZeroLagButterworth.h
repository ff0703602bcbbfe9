#pragma once
// ZeroLagButterworth: a low-pass filter for measured or simulated motions and
// loads: a Butterworth filter of order N run forward and then backward over the
// samples ("filtfilt"), so the phase shifts cancel (zero lag) and the
// magnitudes multiply. With the cutoff pre-warped (bilinear transform), the
// combined response is
//     |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2N)),
// 1/2 (-6 dB) at the cutoff fc, falling as a 2N-order filter beyond it.
//
// Orders in use: the seed filters output kinematics with a "zero-lag low-pass
// second-order Butterworth filter with a cutoff frequency of 6 Hz" (Chapter 4,
// Dynamic Simulation; Chapter 5): passOrder = 2. CMC's input time series
// (TimeSeriesColumns) use passOrder = 4, the default here for that reason.
// Not OpenSim's own: its lowpass_cutoff_frequency_for_coordinates runs a
// 3rd-order Butterworth forward and backward. "Order" here is always that of
// each pass (some texts call a 2nd-order filter run twice "4th order").
//
// Edge handling (the only place results can differ from other filtfilt's):
// both ends are extended by odd reflection about the end sample
// (x[-k] = 2 x[0] - x[k]), which keeps value and slope continuous, and each
// pass (and each second-order section) starts in the steady state of the
// first sample it sees, so a constant passes unchanged with no start-up
// transient. This is scipy.signal.sosfiltfilt(..., padtype='odd',
// padlen=zeroLagPadLength(...)) exactly; scipy's default padlen is shorter
// (3 (2 sections + 1)), so its first and last ~1/fc seconds differ slightly,
// identical beyond (tests/test_zero_lag_butterworth_scipy.py bounds both).
#include <vector>

namespace kneesim {

/// Filter uniformly sampled data with a zero-lag Butterworth low-pass of
/// passOrder (1..8) per pass. Throws std::invalid_argument unless
/// 0 < cutoff_Hz < sampleRate_Hz / 2, 1 <= passOrder <= 8 and there are at
/// least 2 samples.
std::vector<double> lowPassZeroLag(const std::vector<double>& samples, double sampleRate_Hz, double cutoff_Hz,
                                   int passOrder = 4);

/// How many samples of odd reflection lowPassZeroLag adds at each end: long
/// enough for the slowest section's transient (time constant 2 Q / (2 pi fc),
/// ~0.42 / fc for 4th order) to decay before the data begin, i.e.
/// max(12, ceil(2 fs / fc * max(1, Q_max(N) / Q_max(4)))), capped at
/// sampleCount - 1.
int zeroLagPadLength(int sampleCount, double sampleRate_Hz, double cutoff_Hz, int passOrder);

}  // namespace kneesim
