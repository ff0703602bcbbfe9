#include "kneesim/ZeroLagButterworth.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kneesim {

namespace {
constexpr int kMaxOrder = 8;

/// One second-order section, transposed direct form II, unit gain at DC (a
/// first-order section has b2 = a2 = 0).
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

/// Quality factor of the analog Butterworth pole pair k (1-based) of order N:
/// the poles exp(i pi (2j + N - 1) / (2N)), j = 1..N, make angles
/// theta_k = (N + 1 - 2k) pi / (2N) with the negative real axis (k = 1 the
/// largest), Q_k = 1 / (2 cos theta_k). (For odd N the remaining pole is real.)
double poleQ(int order, int k) {
    return 1 / (2 * std::cos((order + 1 - 2 * k) * M_PI / (2.0 * order)));
}

/// Largest Q (slowest-decaying section) of order N; a first-order filter
/// decays like Q = 1/2.
double maxQ(int order) {
    return order >= 2 ? poleQ(order, 1) : 0.5;
}

/// The order-N Butterworth as floor(N/2) second-order sections (plus one
/// first-order section when N is odd), by the bilinear transform with the
/// cutoff pre-warped (K = tan(pi fc / fs)) so the digital -3 dB point is fc.
/// Fills `sections`, returns how many.
int butterworthSections(int order, double sampleRate_Hz, double cutoff_Hz, Biquad* sections) {
    const double K = std::tan(M_PI * cutoff_Hz / sampleRate_Hz);
    int count = 0;
    for (int k = 1; k <= order / 2; ++k) {
        const double Q = poleQ(order, k), norm = 1 / (1 + K / Q + K * K);
        Biquad& s = sections[count++];
        s.b0 = K * K * norm;
        s.b1 = 2 * s.b0;
        s.b2 = s.b0;
        s.a1 = 2 * (K * K - 1) * norm;
        s.a2 = (1 - K / Q + K * K) * norm;
    }
    if (order % 2 == 1) {  // H(s) = 1 / (s + 1) -> K (1 + z^-1) / ((1 + K) + (K - 1) z^-1)
        Biquad& s = sections[count++];
        s.b0 = K / (1 + K);
        s.b1 = s.b0;
        s.b2 = 0;
        s.a1 = (K - 1) / (K + 1);
        s.a2 = 0;
    }
    return count;
}

void checkArguments(int sampleCount, double sampleRate_Hz, double cutoff_Hz, int passOrder) {
    if (sampleCount < 2) throw std::invalid_argument("lowPassZeroLag: need at least 2 samples");
    if (!(sampleRate_Hz > 0) || !std::isfinite(sampleRate_Hz))
        throw std::invalid_argument("lowPassZeroLag: the sample rate must be a positive number (got " +
                                    std::to_string(sampleRate_Hz) + " Hz)");
    if (!(cutoff_Hz > 0 && cutoff_Hz < sampleRate_Hz / 2))
        throw std::invalid_argument("lowPassZeroLag: the cutoff (" + std::to_string(cutoff_Hz) +
                                    " Hz) must be above 0 and below half the sample rate (" +
                                    std::to_string(sampleRate_Hz / 2) + " Hz)");
    if (passOrder < 1 || passOrder > kMaxOrder)
        throw std::invalid_argument("lowPassZeroLag: the order of each pass must be 1 to " + std::to_string(kMaxOrder) +
                                    " (got " + std::to_string(passOrder) + ")");
}
}  // namespace

int zeroLagPadLength(int sampleCount, double sampleRate_Hz, double cutoff_Hz, int passOrder) {
    checkArguments(sampleCount, sampleRate_Hz, cutoff_Hz, passOrder);
    const double slowness = std::max(1.0, maxQ(passOrder) / maxQ(4));
    return std::min(sampleCount - 1, std::max(12, int(std::ceil(2 * sampleRate_Hz / cutoff_Hz * slowness))));
}

std::vector<double> lowPassZeroLag(const std::vector<double>& samples, double sampleRate_Hz, double cutoff_Hz,
                                   int passOrder) {
    const int n = int(samples.size());
    const int pad = zeroLagPadLength(n, sampleRate_Hz, cutoff_Hz, passOrder);  // checks the arguments
    Biquad sections[(kMaxOrder + 1) / 2];
    const int sectionCount = butterworthSections(passOrder, sampleRate_Hz, cutoff_Hz, sections);

    std::vector<double> x;
    x.reserve(n + 2 * pad);
    for (int k = pad; k >= 1; --k) x.push_back(2 * samples[0] - samples[k]);
    x.insert(x.end(), samples.begin(), samples.end());
    for (int k = 1; k <= pad; ++k) x.push_back(2 * samples[n - 1] - samples[n - 1 - k]);

    for (int i = 0; i < sectionCount; ++i) sections[i].filterInPlace(x);
    std::reverse(x.begin(), x.end());
    for (int i = 0; i < sectionCount; ++i) sections[i].filterInPlace(x);
    std::reverse(x.begin(), x.end());
    return std::vector<double>(x.begin() + pad, x.begin() + pad + n);
}

}  // namespace kneesim
