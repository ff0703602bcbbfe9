#include "kneesim/StaticEquilibrium.h"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

namespace kneesim {

SimTK::Vector calcGeneralizedAppliedForces(const SimTK::MultibodySystem& system, const SimTK::State& state) {
    system.realize(state, SimTK::Stage::Dynamics);
    const SimTK::SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    SimTK::Vector residual;
    // residual = M*udot + C(u) - f_applied; with udot = 0 and u = 0 it is -f.
    matter.calcResidualForceIgnoringConstraints(state, system.getMobilityForces(state, SimTK::Stage::Dynamics),
                                                system.getRigidBodyForces(state, SimTK::Stage::Dynamics),
                                                SimTK::Vector(state.getNU(), 0.0), residual);
    return -residual;
}


EquilibriumResult solveStaticEquilibrium(const SimTK::MultibodySystem& system, SimTK::State& s,
                                         const std::vector<SimTK::QIndex>& freeQ,
                                         const EquilibriumOptions& opt) {
    EquilibriumResult r;
    if (s.getNQ() != s.getNU()) {
        r.message = "the model has nq != nu (quaternion joints?): q and u indices differ";
        return r;
    }
    s.updU() = 0;
    const int n = int(freeQ.size());
    // The callback (e.g. muscle fibers back in equilibrium) runs at every
    // point, finite-difference points included, so the stiffness includes the
    // muscles' series compliance; it must be accurate far below the FD step.
    auto residualAt = [&](SimTK::State& st) {
        if (opt.onConfigurationChange) opt.onConfigurationChange(st);
        SimTK::Vector f = calcGeneralizedAppliedForces(system, st);
        Eigen::VectorXd out(n);
        for (int i = 0; i < n; ++i) out[i] = f[int(freeQ[i])];
        return out;
    };
    Eigen::VectorXd f = residualAt(s);
    Eigen::MatrixXd J(n, n);
    double lambda = 1e-6;
    double fdStep = opt.finiteDifferenceStep;
    for (r.iterations = 0; r.iterations < opt.maxIterations; ++r.iterations) {
        r.residual = f.cwiseAbs().maxCoeff();
        if (!std::isfinite(r.residual)) {
            r.message = "non-finite generalized force";
            return r;
        }
        if (r.residual <= opt.forceTolerance) {
            r.converged = true;
            return r;
        }
        // Stiffness by forward differences: J = df/dq (negative definite near a
        // stable equilibrium).
        for (int j = 0; j < n; ++j) {
            double& q = s.updQ()[int(freeQ[j])];
            const double q0 = q;
            q = q0 + fdStep;
            J.col(j) = (residualAt(s) - f) / fdStep;
            q = q0;
        }
        // Levenberg-Marquardt step on the residual: Newton's step where the
        // forces are smooth, bending toward steepest descent of |f|^2 (larger
        // lambda) where contact and ligament engagement make them kinked.
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * f;
        Eigen::VectorXd q0(n);
        for (int j = 0; j < n; ++j) q0[j] = s.getQ()[int(freeQ[j])];
        const double norm0 = f.norm();
        Eigen::VectorXd fNew;
        bool accepted = false;
        for (int k = 0; k < 16 && !accepted; ++k) {
            Eigen::MatrixXd A = JtJ;
            for (int j = 0; j < n; ++j) A(j, j) += lambda * std::max(JtJ(j, j), 1e-12);
            Eigen::VectorXd dq = A.ldlt().solve(-g);
            if (!dq.allFinite()) { lambda *= 10; continue; }
            // Shorten (keeping the direction) so no coordinate moves more than its limit.
            double scale = 1.0;
            for (int j = 0; j < n; ++j) {
                double lim = j < int(opt.maxStepPerQ.size()) ? opt.maxStepPerQ[j] : opt.maxStep;
                if (std::abs(dq[j]) * scale > lim) scale = lim / std::abs(dq[j]);
            }
            dq *= scale;
            for (int j = 0; j < n; ++j) s.updQ()[int(freeQ[j])] = q0[j] + dq[j];
            fNew = residualAt(s);
            if (fNew.allFinite() && fNew.norm() < norm0) {
                accepted = true;
                lambda = std::max(lambda / 3, 1e-9);
            } else {
                lambda *= 4;
            }
        }
        if (!accepted) {
            for (int j = 0; j < n; ++j) s.updQ()[int(freeQ[j])] = q0[j];
            f = residualAt(s);
            // No decrease in any direction tried: the stiffness from a tiny
            // difference step is unreliable where many triangles engage and
            // ligaments go taut (kinks in the force). Retry with a coarser,
            // smoothing step before giving up.
            if (fdStep < 1e3 * opt.finiteDifferenceStep) {
                fdStep *= 10;
                lambda = 1e-3;
                continue;
            }
            r.residual = f.cwiseAbs().maxCoeff();
            std::ostringstream msg;
            msg << "stalled after " << r.iterations << " iterations (residual " << r.residual << ")";
            r.message = msg.str();
            return r;
        }
        f = fNew;
    }
    r.residual = f.cwiseAbs().maxCoeff();
    r.converged = r.residual <= opt.forceTolerance;
    std::ostringstream msg;
    msg << "no equilibrium after " << r.iterations << " iterations (residual " << r.residual << ")";
    if (!r.converged) r.message = msg.str();
    return r;
}

}  // namespace kneesim
