#pragma once
// ViewFolder: what kneesim-view replays from a results folder: its states
// table and the model the run used.
//  - states: --states, else RESULTS_DIR/states.sto, else the one states.sto in
//    its subfolders (two levels: a loading condition's cmc/); several: an
//    error listing them (a gait folder holds one per knee);
//  - model: --model, else the "model" of the first summary.json found in the
//    states table's folder or up to two folders above it (the recording run's).
#include <string>

namespace kneesim::program {

struct ViewFolder {
    std::string statesFile, modelFile;
    /// The summary.json that named the model (empty with --model): a gait
    /// knee's also names its trial, whose loads the replay draws.
    std::string summaryFile;
};

/// Throws InputError naming the folder or file and what was expected.
ViewFolder resolveViewFolder(const std::string& folder, const std::string& modelOption,
                             const std::string& statesOption);

}  // namespace kneesim::program
