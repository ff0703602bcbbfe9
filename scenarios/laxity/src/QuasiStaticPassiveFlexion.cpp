#include "kneesim/QuasiStaticPassiveFlexion.h"

#include "PassiveFlexionRows.h"

#include "kneesim/CartilageContact.h"
#include "kneesim/KneeModel.h"
#include "kneesim/LigamentSet.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace kneesim {

PassiveFlexionResult runQuasiStaticPassiveFlexion(const LaxityRig& rig, const LaxityOptions& o, StopToken stop) {
    const double step_deg = o.passiveStep_deg, max_deg = o.passiveMaxFlexion_deg;
    if (!(step_deg > 0)) throw std::invalid_argument("quasi-static passive flexion: the step (deg) must be positive");
    if (!(max_deg > 0 && max_deg <= 120))
        throw std::invalid_argument("quasi-static passive flexion: the maximum flexion must be in (0, 120] deg");
    const KneeModel& m = rig.model();
    PassiveFlexionResult res;
    char method[120];
    std::snprintf(method, sizeof method, "quasi-static: one equilibrium every %g deg, 0 -> %g deg", step_deg, max_deg);
    res.method = method;
    PassiveFlexionRows rows(m, o.passiveTrackedBundles, res);
    std::vector<std::string> labels = rows.labels();
    // Per plateau: normal force and centre of pressure in the tibia frame (the
    // contact path; NaN where a plateau carries nothing).
    const CartilageContact* contact = m.contact();
    const int np = contact ? contact->getNumPlanes() : 0;
    for (int p = 0; p < np; ++p)
        for (const char* q : {"_force_N", "_cop_x_mm", "_cop_y_mm", "_cop_z_mm"})
            labels.push_back("contact_" + contact->getPlane(p).name + q);
    res.table = StoTable("passive_flexion_quasistatic", labels);

    SimTK::State s = m.initialState();
    // Equal steps, then the maximum itself if it is not on the grid.
    const int n = int(std::floor(max_deg / step_deg + 1e-9));
    const bool offGrid = max_deg - n * step_deg > 1e-9;
    for (int k = 0; k <= n + (offGrid ? 1 : 0); ++k) {
        const double flexion_deg = k <= n ? k * step_deg : max_deg;
        if (stop.requested()) {
            res.interrupted = true;
            res.failure = "interrupted at " + std::to_string(flexion_deg) + " deg";
            return res;
        }
        EquilibriumResult r = rig.solveNeutral(s, flexion_deg, o);
        if (!r.converged) {
            res.failure = "no equilibrium at " + std::to_string(flexion_deg) + " deg: " + r.message;
            return res;
        }
        m.system().realize(s, SimTK::Stage::Position);
        if (k == 0) rows.setReference(s);
        std::vector<double> row = rows.row(s);
        for (int p = 0; p < np; ++p) {
            const SimTK::Vec3 cop = contact->getCenterOfPressure(s, p);
            row.insert(row.end(), {contact->getNormalForce(s, p), 1000 * cop[0], 1000 * cop[1], 1000 * cop[2]});
        }
        res.table.appendRow(flexion_deg, row);
    }
    res.ok = true;
    return res;
}

PassiveFlexionResult runPassiveFlexionPath(const LaxityRig& rig, const LaxityOptions& o, StopToken stop) {
    return o.passivePath == LaxityOptions::PassivePath::Dynamic ? rig.runPassiveFlexion(o, stop)
                                                                : runQuasiStaticPassiveFlexion(rig, o, stop);
}

}  // namespace kneesim
