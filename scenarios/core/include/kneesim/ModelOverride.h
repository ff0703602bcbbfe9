#pragma once
// ModelOverride: one change to a ligament bundle of a model, written as text so
// that a sweep case (SweepRunner.h), a command line or a Python call can carry it:
//     BUNDLE.FIELD=VALUE     set the field to VALUE
//     BUNDLE.FIELD+=VALUE    add VALUE to the model file's value (e.g. reference_strain+=0.01)
//     BUNDLE.FIELD*=VALUE    multiply the model file's value by VALUE (e.g. stiffness*=2)
// Fields are those of ModelFile.h setLigamentParameter (stiffness,
// reference_strain, toe_region_strain, damping). Relative changes apply to the
// value the model file gives, so a case reads the same whatever ran before it.
#include "kneesim/ModelSpec.h"

#include <memory>
#include <string>
#include <vector>

namespace kneesim {

struct ModelOverride {
    enum class Operation { Set, Add, Scale };
    std::string bundle, field;
    Operation operation = Operation::Set;
    double value = 0;
    std::string text;  ///< as given
};

/// Parse one override; InputError naming `origin` and the text unless it has
/// the form above with non-empty names and a finite VALUE.
ModelOverride parseModelOverride(const std::string& text, const std::string& origin);

/// Apply the overrides in order. InputError naming `origin` and the override
/// for an unknown bundle or field, or a result out of the field's bounds
/// (LigamentParams::check, e.g. a negative stiffness).
void applyModelOverrides(ModelSpec& spec, const std::vector<ModelOverride>& overrides, const std::string& origin);

/// The one way every program (`--remove B1,B2`, `--set BUNDLE.FIELD[+*]=VALUE`,
/// repeatable) and every Python run (`remove=`, `set=`) changes a model before
/// it is built: the bundles removed first, then the overrides in order.
struct ModelChanges {
    std::vector<std::string> removedBundles;
    std::vector<ModelOverride> overrides;
    bool empty() const { return removedBundles.empty() && overrides.empty(); }
    /// One line per change ("removed aACL", "set LCL.stiffness*=2"), for a
    /// study's notes and summaries.
    std::vector<std::string> notes() const;
    /// The same changes as program options ("--remove", "aACL", "--set", ...),
    /// for a worker process that must build the same model.
    std::vector<std::string> arguments() const;
};

/// Parse `--set` texts (parseModelOverride; InputError naming `setOrigin`)
/// and take `--remove` names (InputError naming `removeOrigin` for an empty one).
ModelChanges parseModelChanges(const std::vector<std::string>& sets, const std::vector<std::string>& removes,
                               const std::string& setOrigin = "--set", const std::string& removeOrigin = "--remove");

/// Remove, then override (InputError naming `origin` for an unknown bundle or
/// field, or a value out of bounds).
void applyModelChanges(ModelSpec& spec, const ModelChanges& changes, const std::string& origin);

/// The changes a results folder's summary.json records under "model_changes"
/// ({"remove": [...], "set": [...]}, as the studies' writers write them; none
/// when the key is absent), so that a replay (viewer, pressure maps) builds the
/// model the run used. InputError naming the file and key if malformed.
ModelChanges readRecordedModelChanges(const std::string& summaryJsonPath);

/// The model a study builds: `inMemory` when given (a ModelSpec a caller built
/// or edited, e.g. from Python), else the file read with loadModelSpec; then
/// `changes` applied.
ModelSpec loadChangedModel(const std::string& file, const std::shared_ptr<const ModelSpec>& inMemory,
                           const ModelChanges& changes, const std::string& origin);

}  // namespace kneesim
