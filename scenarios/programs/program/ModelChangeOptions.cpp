#include "program/ModelChangeOptions.h"

namespace kneesim::program {

void ModelChangeOptions::declare(CLI::App& app) {
    app.add_option("--remove", removes_, "ligament bundles to remove, comma-separated (e.g. aACL,pACL)")
        ->delimiter(',');
    app.add_option("--set", sets_,
                   "BUNDLE.FIELD=VALUE, BUNDLE.FIELD+=VALUE or BUNDLE.FIELD*=VALUE (fields: stiffness, "
                   "reference_strain, toe_region_strain, damping); repeatable, applied in order after --remove");
}

ModelChanges ModelChangeOptions::changes() const {
    return parseModelChanges(sets_, removes_);
}

}  // namespace kneesim::program
