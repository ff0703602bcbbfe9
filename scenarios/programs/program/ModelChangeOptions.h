#pragma once
// ModelChangeOptions: `--set` and `--remove`, the same in every program that
// runs a model (kneesim-laxity, -passive-path, -passive-envelope, -cmc,
// -loading, -gait), read into the studies' one ModelChanges (ModelOverride.h):
//     --remove aACL,pACL                 bundles removed (applied first)
//     --set LCL.stiffness=4000           set a field
//     --set pPCL.reference_strain+=0.01  add to the model file's value
//     --set LCL.stiffness*=2             scale the model file's value
#include "kneesim/ModelOverride.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace kneesim::program {

class ModelChangeOptions {
public:
    /// Adds --set (repeatable) and --remove (comma-separated, repeatable).
    void declare(CLI::App& app);
    /// After parsing: the changes, InputError naming --set for a malformed one.
    ModelChanges changes() const;
    bool given() const { return !sets_.empty() || !removes_.empty(); }

private:
    std::vector<std::string> sets_, removes_;
};

}  // namespace kneesim::program
