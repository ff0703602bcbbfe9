#include "kneesim/PassivePathRoughness.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kneesim {

namespace {

// Value at offset x0 (in samples, relative to the window centre) of the
// least-squares quadratic through y[c - m .. c + m] (abscissae -m .. m).
// Normal equations of the orthogonal basis 1, x, x^2 - S2/N on symmetric
// abscissae: each coefficient is an independent projection.
double quadraticFitAt(const std::vector<double>& y, int c, int m, double x0) {
    const int n = 2 * m + 1;
    double s2 = 0, s4 = 0;
    for (int x = -m; x <= m; ++x) {
        s2 += x * x;
        s4 += double(x) * x * x * x;
    }
    const double mean2 = s2 / n;
    double a0 = 0, a1 = 0, a2 = 0, p2 = 0;
    for (int x = -m; x <= m; ++x) {
        const double v = y[c + x], q = x * x - mean2;
        a0 += v;
        a1 += v * x;
        a2 += v * q;
        p2 += q * q;
    }
    a0 /= n;
    a1 /= s2;
    a2 /= p2;
    return a0 + a1 * x0 + a2 * (x0 * x0 - mean2);
}

}  // namespace

std::vector<double> trendResiduals(const std::vector<double>& y, int halfWidth) {
    const int n = static_cast<int>(y.size());
    if (halfWidth < 2) throw std::invalid_argument("measureRoughness: halfWidth must be at least 2");
    if (n < 2 * halfWidth + 1)
        throw std::invalid_argument("measureRoughness: need at least " + std::to_string(2 * halfWidth + 1) +
                                    " samples, got " + std::to_string(n));
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
        const int c = i < halfWidth ? halfWidth : (i >= n - halfWidth ? n - 1 - halfWidth : i);
        r[i] = y[i] - quadraticFitAt(y, c, halfWidth, i - c);
    }
    return r;
}

Roughness measureRoughness(const std::vector<double>& y, int halfWidth) {
    const std::vector<double> res = trendResiduals(y, halfWidth);
    Roughness r;
    for (int i = 0; i < static_cast<int>(res.size()); ++i)
        if (std::abs(res[i]) > r.maxResidual || r.atSample < 0) {
            r.maxResidual = std::abs(res[i]);
            r.atSample = i;
        }
    return r;
}

std::vector<double> resampleOnRisingBranch(const std::vector<double>& x, const std::vector<double>& y, double step,
                                           double xmax) {
    std::vector<double> out;
    size_t j = 0;
    for (int k = 0; k * step <= xmax + 1e-9; ++k) {
        const double g = k * step;
        while (j + 1 < x.size() && x[j + 1] < g && x[j + 1] >= x[j]) ++j;
        if (j + 1 >= x.size() || x[j + 1] < x[j]) break;
        const double t = (g - x[j]) / (x[j + 1] - x[j]);
        out.push_back(y[j] + std::clamp(t, 0.0, 1.0) * (y[j + 1] - y[j]));
    }
    return out;
}

}  // namespace kneesim
