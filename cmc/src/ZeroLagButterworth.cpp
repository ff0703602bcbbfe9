#include "kneesim/ZeroLagButterworth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kneesim {

namespace {
/// One second-order section, transposed direct form II, unit gain at DC.
struct Biquad {
    double b0, b1, b2, a1, a2;

    /// Run over x in place, starting in the steady state of a constant x[0]
    /// (for unit DC gain: z2 = (b2 - a2) x0, z1 = (b1 - a1) x0 + z2).
    void filterInPlace(std::vector<double>& x) const {
        double z2 = (b2 - a2) * x[0];
        double z1 = (b1 - a1) * x[0] + z2;
        for (double& v : x) {
            const double in = v, out = b0 * in + z1;
            z1 = b1 * in - a1 * out + z2;
            z2 = b2 * in - a2 * out;
            v = out;
        }
    }
};

/// The 4th-order Butterworth as two sections with Q = 1 / (2 cos(pi/8)) and
/// 1 / (2 cos(3 pi/8)) (its analog pole pairs), by the bilinear transform with
/// the cutoff pre-warped (K = tan(pi fc / fs)) so the digital -3 dB point is fc.
std::array<Biquad, 2> butterworth4(double sampleRate_Hz, double cutoff_Hz) {
    const double K = std::tan(M_PI * cutoff_Hz / sampleRate_Hz);
    std::array<Biquad, 2> sections{};
    const double Qs[2] = {1 / (2 * std::cos(M_PI / 8)), 1 / (2 * std::cos(3 * M_PI / 8))};
    for (int i = 0; i < 2; ++i) {
        const double Q = Qs[i], norm = 1 / (1 + K / Q + K * K);
        Biquad& s = sections[i];
        s.b0 = K * K * norm;
        s.b1 = 2 * s.b0;
        s.b2 = s.b0;
        s.a1 = 2 * (K * K - 1) * norm;
        s.a2 = (1 - K / Q + K * K) * norm;
    }
    return sections;
}
}  // namespace

std::vector<double> lowPassZeroLag(const std::vector<double>& samples, double sampleRate_Hz, double cutoff_Hz) {
    const int n = int(samples.size());
    if (n < 2) throw std::invalid_argument("lowPassZeroLag: need at least 2 samples");
    if (!(cutoff_Hz > 0 && cutoff_Hz < sampleRate_Hz / 2))
        throw std::invalid_argument("lowPassZeroLag: the cutoff (" + std::to_string(cutoff_Hz) +
                                    " Hz) must be above 0 and below half the sample rate (" +
                                    std::to_string(sampleRate_Hz / 2) + " Hz)");
    const auto sections = butterworth4(sampleRate_Hz, cutoff_Hz);

    // Odd reflection about each end sample (2 x0 - x_k): long enough for the
    // slowest section's transient (time constant 2Q / (2 pi fc), ~0.42 / fc)
    // to decay before the data begin, limited by the data length.
    const int pad = std::min(n - 1, std::max(12, int(std::ceil(2 * sampleRate_Hz / cutoff_Hz))));
    std::vector<double> x;
    x.reserve(n + 2 * pad);
    for (int k = pad; k >= 1; --k) x.push_back(2 * samples[0] - samples[k]);
    x.insert(x.end(), samples.begin(), samples.end());
    for (int k = 1; k <= pad; ++k) x.push_back(2 * samples[n - 1] - samples[n - 1 - k]);

    for (const Biquad& s : sections) s.filterInPlace(x);
    std::reverse(x.begin(), x.end());
    for (const Biquad& s : sections) s.filterInPlace(x);
    std::reverse(x.begin(), x.end());
    return std::vector<double>(x.begin() + pad, x.begin() + pad + n);
}

}  // namespace kneesim
