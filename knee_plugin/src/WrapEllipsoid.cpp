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

// Arc length of theta -> r * (cos(theta) e1 + sin(theta) e2) over [th1, th2]
// by Gauss-Legendre. With phi = theta - mid and the basis turned to mid
// (E1 = cos(mid) e1 + sin(mid) e2, E2 = -sin(mid) e1 + cos(mid) e2) the tangent
// is r * (cos(phi) E2 - sin(phi) E1), so the symmetric nodes +-phi share one
// sincos and the squared norms come from three dot products.
double arcLength(const Vec3& e1, const Vec3& e2, double th1, double th2, const Vec3& r) {
    const GaussLegendre& g = gl();
    const double half = 0.5 * (th2 - th1), mid = 0.5 * (th1 + th2);
    const double cm = std::cos(mid), sm = std::sin(mid);
    const Vec3 R1 = mul(r, cm * e1 + sm * e2), R2 = mul(r, cm * e2 - sm * e1);
    const double a = ~R2 * R2, c = ~R1 * R1, b2 = 2 * (~R1 * R2);
    double arc = 0;
    for (int k = kGL / 2; k < kGL; ++k) {  // x[k] > 0; its mirror x[kGL-1-k] = -x[k]
        const double phi = half * g.x[k];
        const double cp = std::cos(phi), sp = std::sin(phi);
        const double base = cp * cp * a + sp * sp * c, cross = cp * sp * b2;
        arc += g.w[k] * (std::sqrt(std::max(base - cross, 0.0)) + std::sqrt(std::max(base + cross, 0.0)));
    }
    return arc * half;
}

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
    res.arcLength = arcLength(e1, e2, th1, th2, r);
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
