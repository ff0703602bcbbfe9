#include "kneesim/NaturalCubicSpline.h"

#include <algorithm>
#include <stdexcept>

namespace kneesim {

NaturalCubicSpline::NaturalCubicSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
    const size_t n = x_.size();
    if (n < 2 || y_.size() != n) throw std::invalid_argument("NaturalCubicSpline: need >= 2 points and equal sizes");
    for (size_t i = 1; i < n; ++i)
        if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("NaturalCubicSpline: x must be strictly increasing");
    // Tridiagonal system for the knot second derivatives (m_0 = m_{n-1} = 0),
    // solved by the Thomas algorithm.
    m_.assign(n, 0.0);
    if (n < 3) return;
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i) {
        double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
        double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
        double r = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
        double denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (r - a * d[i - 1]) / denom;
    }
    for (size_t i = n - 2; i >= 1; --i) {
        m_[i] = d[i] - c[i] * m_[i + 1];
        if (i == 1) break;
    }
}

int NaturalCubicSpline::interval(double x) const {
    auto it = std::upper_bound(x_.begin(), x_.end(), x);
    int i = int(it - x_.begin()) - 1;
    return std::clamp(i, 0, int(x_.size()) - 2);
}

double NaturalCubicSpline::value(double x) const {
    const int n = int(x_.size());
    if (x < x_[0]) return y_[0] + derivative(x_[0], 1) * (x - x_[0]);
    if (x > x_[n - 1]) return y_[n - 1] + derivative(x_[n - 1], 1) * (x - x_[n - 1]);
    int i = interval(x);
    double h = x_[i + 1] - x_[i], A = (x_[i + 1] - x) / h, B = (x - x_[i]) / h;
    return A * y_[i] + B * y_[i + 1] + ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6;
}

double NaturalCubicSpline::derivative(double x, int order) const {
    const int n = int(x_.size());
    if (order <= 0) return value(x);
    const bool below = x < x_[0], above = x > x_[n - 1];
    if ((below || above) && order >= 2) return 0.0;  // linear continuation
    double xe = below ? x_[0] : above ? x_[n - 1] : x;
    int i = interval(xe);
    double h = x_[i + 1] - x_[i], A = (x_[i + 1] - xe) / h, B = (xe - x_[i]) / h;
    switch (order) {
        case 1:
            return (y_[i + 1] - y_[i]) / h - (3 * A * A - 1) * h * m_[i] / 6 + (3 * B * B - 1) * h * m_[i + 1] / 6;
        case 2: return A * m_[i] + B * m_[i + 1];
        case 3: return (m_[i + 1] - m_[i]) / h;
        default: return 0.0;
    }
}

}  // namespace kneesim
