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
    auto residualAt = [&](SimTK::State& st) {
        if (opt.onConfigurationChange) opt.onConfigurationChange(st);
        SimTK::Vector f = calcGeneralizedAppliedForces(system, st);
        Eigen::VectorXd out(n);
        for (int i = 0; i < n; ++i) out[i] = f[int(freeQ[i])];
        return out;
    };
    Eigen::VectorXd f = residualAt(s);
    Eigen::MatrixXd J(n, n);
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
            q = q0 + opt.finiteDifferenceStep;
            J.col(j) = (residualAt(s) - f) / opt.finiteDifferenceStep;
            q = q0;
        }
        Eigen::VectorXd dq = J.colPivHouseholderQr().solve(-f);
        if (!dq.allFinite()) dq = -f * 1e-6;  // singular stiffness: tiny gradient-like step
        double biggest = dq.cwiseAbs().maxCoeff();
        if (biggest > opt.maxStep) dq *= opt.maxStep / biggest;
        // Backtracking on the residual norm.
        const double norm0 = f.norm();
        Eigen::VectorXd q0(n);
        for (int j = 0; j < n; ++j) q0[j] = s.getQ()[int(freeQ[j])];
        double alpha = 1.0;
        Eigen::VectorXd fNew;
        for (int k = 0; k < 12; ++k, alpha *= 0.5) {
            for (int j = 0; j < n; ++j) s.updQ()[int(freeQ[j])] = q0[j] + alpha * dq[j];
            fNew = residualAt(s);
            if (fNew.norm() < norm0 || k == 11) break;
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
