#include "kneesim/WrapEllipsoid.h"

#include <algorithm>
#include <array>
#include <cmath>

using SimTK::Vec3;

namespace kneesim {

namespace {
constexpr int kGL = 16;

struct GaussLegendre {
    std::array<double, kGL> x{}, w{};  // on [-1, 1]
    GaussLegendre() {
        const int n = kGL;
        for (int i = 0; i < (n + 1) / 2; ++i) {
            double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
            for (int it = 0; it < 100; ++it) {
                double p1 = 1, p2 = 0;
                for (int j = 1; j <= n; ++j) {
                    const double p3 = p2;
                    p2 = p1;
                    p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
                }
                dp = n * (z * p1 - p2) / (z * z - 1);
                const double z1 = z;
                z = z1 - p1 / dp;
                if (std::abs(z - z1) < 1e-15) break;
            }
            x[i] = -z;
            x[n - 1 - i] = z;
            w[i] = w[n - 1 - i] = 2.0 / ((1 - z * z) * dp * dp);
        }
    }
};
const GaussLegendre& gl() {
    static const GaussLegendre g;
    return g;
}

inline Vec3 mul(const Vec3& a, const Vec3& b) { return Vec3(a[0] * b[0], a[1] * b[1], a[2] * b[2]); }

// Length-only evaluation; fills T1/T2/arc when active.
WrapResult evalEllipsoid(const Vec3& p, const Vec3& b, const Vec3& r) {
    WrapResult res;
    const Vec3 inv(1 / r[0], 1 / r[1], 1 / r[2]);
    const Vec3 pu = mul(p, inv), bu = mul(b, inv);
    const double dp = pu.norm(), db = bu.norm();
    res.length = (p - b).norm();
    if (!(dp > 1) || !(db > 1)) return res;  // end point inside: skip
    const Vec3 e1 = pu / dp;
    Vec3 w = bu - (~bu * e1) * e1;
    double wn = w.norm();
    if (wn < 1e-12 * db) {
        if (~bu * e1 > 0) return res;  // same ray: segment stays outside
        // Opposite through the centre: any plane; pick a deterministic one.
        const Vec3 t = (std::abs(e1[0]) < 0.9) ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        w = t - (~t * e1) * e1;
        wn = w.norm();
    }
    const Vec3 e2 = w / wn;
    const double beta = std::atan2(~bu * e2, ~bu * e1);  // in (0, pi]
    const double aP = std::acos(1 / dp), aB = std::acos(1 / db);
    const double arcAng = beta - aP - aB;
    if (!(arcAng > 0)) return res;
    const double th1 = aP, th2 = beta - aB;
    res.active = true;
    res.T1 = mul(r, std::cos(th1) * e1 + std::sin(th1) * e2);
    res.T2 = mul(r, std::cos(th2) * e1 + std::sin(th2) * e2);
    const GaussLegendre& g = gl();
    const double half = 0.5 * arcAng, mid = 0.5 * (th1 + th2);
    double arc = 0;
    for (int k = 0; k < kGL; ++k) {
        const double th = mid + half * g.x[k];
        const Vec3 t = mul(r, -std::sin(th) * e1 + std::cos(th) * e2);
        arc += g.w[k] * t.norm();
    }
    res.arcLength = arc * half;
    res.length = (p - res.T1).norm() + res.arcLength + (b - res.T2).norm();
    return res;
}
}  // namespace

WrapResult wrapEllipsoid(const Vec3& p, const Vec3& b, const Vec3& radii, bool withGradient) {
    WrapResult res = evalEllipsoid(p, b, radii);
    if (!withGradient) return res;
    if (!res.active) {
        if (res.length > 0) {
            res.gradP = (p - b) / res.length;
            res.gradB = -res.gradP;
        }
        return res;
    }
    // Central differences of the closed-form length in the wrap frame.
    const double h = 1e-5 * std::min(radii[0], std::min(radii[1], radii[2]));
    for (int i = 0; i < 3; ++i) {
        Vec3 pp = p, pm = p, bp = b, bm = b;
        pp[i] += h;
        pm[i] -= h;
        bp[i] += h;
        bm[i] -= h;
        res.gradP[i] = (evalEllipsoid(pp, b, radii).length - evalEllipsoid(pm, b, radii).length) / (2 * h);
        res.gradB[i] = (evalEllipsoid(p, bp, radii).length - evalEllipsoid(p, bm, radii).length) / (2 * h);
    }
    return res;
}

}  // namespace kneesim
