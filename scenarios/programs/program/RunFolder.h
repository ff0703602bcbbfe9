#pragma once
// RunFolder: a program's results written as one transaction.
//
// For a destination OUT (a results folder, or a single output file):
//   - before any work the constructor checks that OUT's parent exists or can
//     be created and is writable, and that OUT is not the wrong kind of thing
//     (a file where a folder is asked for, or the reverse); it then creates
//     the run's own fresh working place OUT.partial-<pid> beside OUT. Any
//     problem is an InputError naming the path.
//   - the run writes only there, so no file of an earlier run ever sits next
//     to this run's files;
//   - finish(Succeeded) swaps the working place into OUT; an existing OUT is
//     kept as OUT.previous (replacing an older OUT.previous). Where the file
//     system allows, the swap is one atomic renameat2(RENAME_EXCHANGE), so OUT
//     always holds one complete run;
//   - finish(Failed) / finish(Interrupted) leave OUT untouched and move the
//     working place to OUT.failed / OUT.interrupted (replacing an older one);
//   - discard() removes the working place (bad input found before anything
//     was written).
// A process killed outright (SIGKILL, power loss) leaves OUT.partial-<pid>.
// The constructor deals with such leftovers first (dealWithLeftoverWorkingPlaces):
// one whose process no longer exists is renamed OUT.abandoned-<pid> (never
// deleted) with a warning naming both paths; one whose process is alive means
// another run is writing the same OUT right now, and the constructor refuses
// (InputError naming the other pid: exit 2).
#include "program/ExitCode.h"

#include <filesystem>
#include <string>
#include <vector>

namespace kneesim::program {

/// What a program writes: a results folder or one file, each transactional
/// (RunFolder below); or InPlace, files inside a folder the program does not
/// own (a report or maps written into an existing results folder, a viewer
/// that writes nothing): no working folder, no swap, no run.json.
enum class OutputKind { Folder, File, InPlace };

class RunFolder {
public:
    /// Throws InputError naming the path if OUT cannot be written.
    explicit RunFolder(const std::filesystem::path& destination, OutputKind kind = OutputKind::Folder);

    /// Where this run writes: the working folder, or the working file path.
    const std::filesystem::path& workingPath() const { return working_; }
    const std::filesystem::path& destination() const { return destination_; }
    OutputKind kind() const { return kind_; }

    /// True while the run has written nothing to its working place.
    bool isEmpty() const;

    /// Move the working place to where `outcome` puts it and return that path:
    /// OUT (Succeeded), OUT.failed (Failed, BadInput), OUT.interrupted. Throws
    /// std::runtime_error naming both paths if a rename fails.
    std::filesystem::path finish(RunOutcome outcome);

    /// Remove the working place (nothing of this run is kept).
    void discard();

    /// OUT with a suffix appended to its last component ("OUT.previous").
    static std::filesystem::path sibling(const std::filesystem::path& destination, const std::string& suffix);

    /// What the constructor found and did that the user should hear about
    /// (a killed run's leftover moved to OUT.abandoned-<pid>).
    const std::vector<std::string>& warnings() const { return warnings_; }

    /// The siblings OUT.partial-<pid> of `destination`: throws InputError
    /// naming the pid if one's process is alive (this run's own pid counts as
    /// dead: its earlier owner is gone); renames each dead one to
    /// OUT.abandoned-<pid> (.2, .3, ... if taken) and returns a warning for each.
    static std::vector<std::string> dealWithLeftoverWorkingPlaces(const std::filesystem::path& destination);

private:
    std::filesystem::path destination_, working_;
    OutputKind kind_;
    std::vector<std::string> warnings_;
};

}  // namespace kneesim::program
