#include "kneesim/WrapCylinder.h"

#include <cmath>

using SimTK::Vec3;

namespace kneesim {

namespace {
constexpr double kTwoPi = 2.0 * M_PI;
inline double wrap2Pi(double x) {  // into [0, 2pi)
    x = std::fmod(x, kTwoPi);
    return x < 0 ? x + kTwoPi : x;
}
inline WrapResult straight(const Vec3& p, const Vec3& b) {
    WrapResult r;
    const Vec3 d = p - b;
    r.length = d.norm();
    if (r.length > 0) {
        r.gradP = d / r.length;
        r.gradB = -r.gradP;
    }
    return r;
}
}  // namespace

WrapResult wrapCylinder(const Vec3& p, const Vec3& b, double R, int quadrant) {
    const double dp = std::hypot(p[0], p[1]);
    const double db = std::hypot(b[0], b[1]);
    if (!(dp > R) || !(db > R)) return straight(p, b);  // end point inside: skip

    const double phiP = std::atan2(p[1], p[0]);
    const double phiB = std::atan2(b[1], b[0]);
    const double dccw = wrap2Pi(phiB - phiP);  // ccw sweep P -> B about +z
    bool ccw;
    if (quadrant == 0) {
        ccw = dccw <= M_PI;  // shorter side; wraps only if the line cuts the cylinder
    } else {
        // The quadrant is a half-plane (local +x, -x, +y or -y side) the path
        // must stay on. A straight segment that clears the cylinder on the
        // allowed side stays straight; one that cuts it, or passes it on the
        // forbidden side, goes round the allowed side (the sweep that contains
        // the quadrant direction). Sweeping a line across the cylinder is then
        // continuous, and a segment far away on the allowed side never wraps.
        const int ax = quadrant > 0 ? quadrant : -quadrant;
        double phiC = (ax == 1) ? 0.0 : 0.5 * M_PI;
        if (quadrant < 0) phiC += M_PI;
        const double ux = std::cos(phiC), uy = std::sin(phiC);
        const double ex = b[0] - p[0], ey = b[1] - p[1], ee = ex * ex + ey * ey;
        double t = ee > 0 ? -(p[0] * ex + p[1] * ey) / ee : 0.0;
        t = std::min(1.0, std::max(0.0, t));
        const double cx = p[0] + t * ex, cy = p[1] + t * ey;  // closest point to the axis
        if (std::hypot(cx, cy) >= R && cx * ux + cy * uy >= 0) return straight(p, b);
        ccw = wrap2Pi(phiC - phiP) < dccw;  // ccw sweep contains the constrained side
    }
    const double sweep = ccw ? dccw : kTwoPi - dccw;
    const double aP = std::acos(R / dp), aB = std::acos(R / db);
    const double arc = sweep - aP - aB;
    if (!(arc > 0)) return straight(p, b);

    const double s = ccw ? 1.0 : -1.0;
    const double th1 = phiP + s * aP, th2 = th1 + s * arc;
    const double l1 = std::sqrt(dp * dp - R * R), l2 = std::sqrt(db * db - R * R);
    const double sArc = R * arc;
    const double H = l1 + sArc + l2, dz = b[2] - p[2];
    WrapResult r;
    r.active = true;
    r.T1 = Vec3(R * std::cos(th1), R * std::sin(th1), p[2] + dz * l1 / H);
    r.T2 = Vec3(R * std::cos(th2), R * std::sin(th2), p[2] + dz * (l1 + sArc) / H);
    r.length = std::sqrt(H * H + dz * dz);
    r.arcLength = r.length * sArc / H;
    // Geodesic: the length is stationary in the tangent points, so its gradient
    // with respect to an end point is the unit vector from its tangent point.
    const Vec3 e1 = p - r.T1, e2 = b - r.T2;
    r.gradP = e1 / e1.norm();
    r.gradB = e2 / e2.norm();
    return r;
}

}  // namespace kneesim
