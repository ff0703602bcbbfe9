#include "program/RunFolder.h"

#include "kneesim/InputError.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>
#include <utility>

namespace kneesim::program {

namespace fs = std::filesystem;

namespace {
void renameOrThrow(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    fs::rename(from, to, ec);
    if (ec) throw std::runtime_error("cannot move '" + from.string() + "' to '" + to.string() + "': " + ec.message());
}

void removeOrThrow(const fs::path& p) {
    std::error_code ec;
    fs::remove_all(p, ec);
    if (ec) throw std::runtime_error("cannot remove '" + p.string() + "': " + ec.message());
}

/// Exchange two existing paths atomically (Linux renameat2); false where the
/// file system does not support it.
bool exchange(const fs::path& a, const fs::path& b) {
#ifdef RENAME_EXCHANGE
    if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) return true;
    if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) return false;
    throw std::runtime_error("cannot swap '" + a.string() + "' into '" + b.string() + "': " + std::strerror(errno));
#else
    (void)a;
    (void)b;
    return false;
#endif
}
/// The pid of a working place named "<OUT name>.partial-<pid>", or 0 when
/// `name` is not one (other suffix, not a positive decimal number).
long partialPid(const std::string& name, const std::string& prefix) {
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
    long pid = 0;
    for (size_t i = prefix.size(); i < name.size(); ++i) {
        if (name[i] < '0' || name[i] > '9' || pid > (1L << 31) / 10) return 0;  // pids are below 2^22 on Linux
        pid = 10 * pid + (name[i] - '0');
    }
    return pid;
}

/// Whether process `pid` exists (EPERM: it exists, owned by another user).
/// The pid may have been reused by an unrelated process since the run that
/// named its folder after it was killed; that case is reported as live too:
/// refusing is safe, the message names the folder to check by hand.
bool processExists(long pid) {
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

/// A name beside `partial` for it that is not taken: OUT.abandoned-<pid>, or
/// OUT.abandoned-<pid>.2, .3, ... (a pid reused by a later killed run).
fs::path freeAbandonedName(const fs::path& destination, long pid) {
    const fs::path first = RunFolder::sibling(destination, ".abandoned-" + std::to_string(pid));
    std::error_code ec;
    fs::path candidate = first;
    for (int n = 2; fs::exists(fs::symlink_status(candidate, ec)); ++n) {
        candidate = first;
        candidate += "." + std::to_string(n);
    }
    return candidate;
}
}  // namespace

std::vector<std::string> RunFolder::dealWithLeftoverWorkingPlaces(const fs::path& destination) {
    fs::path parent = destination.parent_path();
    if (parent.empty()) parent = ".";
    const std::string prefix = destination.filename().string() + ".partial-";
    std::vector<std::pair<long, fs::path>> leftovers;
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec))
        if (const long pid = partialPid(it->path().filename().string(), prefix))
            leftovers.emplace_back(pid, it->path());
    if (ec) throw InputError(parent.string(), "", "cannot list the folder the results go in: " + ec.message());
    std::sort(leftovers.begin(), leftovers.end());
    const long self = static_cast<long>(::getpid());
    // First every live one (refuse before moving anything), then the dead ones.
    for (const auto& [pid, path] : leftovers)
        if (pid != self && processExists(pid))
            throw InputError(destination.string(), "",
                             "another run (pid " + std::to_string(pid) + ") is writing these results now (its folder " +
                                 path.filename().string() +
                                 " exists and the process is alive); wait for it to finish, stop it, or choose "
                                 "another --out");
    std::vector<std::string> warnings;
    for (const auto& [pid, path] : leftovers) {
        // Dead, or our own pid: the process that wrote it (killed outright) is
        // gone. Kept for the user under a name no run ever writes to.
        const fs::path abandoned = freeAbandonedName(destination, pid);
        fs::rename(path, abandoned, ec);
        if (ec)
            throw InputError(path.string(), "",
                             "the working folder of an earlier run that was killed (pid " + std::to_string(pid) +
                                 ") cannot be moved to " + abandoned.string() + ": " + ec.message());
        warnings.push_back("the results of an earlier run that was killed before it finished (pid " +
                           std::to_string(pid) + ", no longer running) were left in " + path.string() + "; moved to " +
                           abandoned.string() + " (delete it when not needed)");
    }
    return warnings;
}

fs::path RunFolder::sibling(const fs::path& destination, const std::string& suffix) {
    fs::path p = destination;
    p += suffix;
    return p;
}

RunFolder::RunFolder(const fs::path& destination, OutputKind kind) : kind_(kind) {
    const std::string what = kind == OutputKind::Folder ? "results folder" : "output file";
    if (destination.empty()) throw InputError("--out", "", "an empty path; expected the " + what + " to write");
    // A trailing slash ("results/") names the folder itself.
    destination_ = destination.filename().empty() ? destination.parent_path() : destination;
    std::error_code ec;
    const fs::file_status st = fs::status(destination_, ec);
    if (kind == OutputKind::Folder && fs::exists(st) && !fs::is_directory(st))
        throw InputError(destination_.string(), "", "exists and is not a folder; expected a " + what);
    if (kind == OutputKind::File && fs::is_directory(st))
        throw InputError(destination_.string(), "", "is a folder; expected the path of an " + what);
    fs::path parent = destination_.parent_path();
    if (parent.empty()) parent = ".";
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
        throw InputError(parent.string(), "",
                         "cannot create the folder the " + what + " goes in (" +
                             (ec ? ec.message() : std::string("not a folder")) + ")");
    if (::access(parent.c_str(), W_OK | X_OK) != 0)
        throw InputError(parent.string(), "", "the folder is not writable (" + std::string(std::strerror(errno)) + ")");
    warnings_ = dealWithLeftoverWorkingPlaces(destination_);
    working_ = sibling(destination_, ".partial-" + std::to_string(::getpid()));
    if (kind == OutputKind::Folder) {
        fs::create_directory(working_, ec);
        if (ec) throw InputError(working_.string(), "", "cannot create the run's working folder: " + ec.message());
    } else {
        std::ofstream probe(working_);
        if (!probe) throw InputError(working_.string(), "", "cannot create the run's working file");
        probe.close();
        fs::remove(working_, ec);
    }
}

bool RunFolder::isEmpty() const {
    std::error_code ec;
    if (!fs::exists(working_, ec)) return true;
    return kind_ == OutputKind::Folder ? fs::is_empty(working_, ec) : fs::file_size(working_, ec) == 0;
}

fs::path RunFolder::finish(RunOutcome outcome) {
    std::error_code ec;
    if (outcome != RunOutcome::Succeeded) {
        const fs::path target = sibling(destination_, outcome == RunOutcome::Interrupted ? ".interrupted" : ".failed");
        if (!fs::exists(working_, ec)) return target;  // a file output that was never written
        removeOrThrow(target);
        renameOrThrow(working_, target);
        return target;
    }
    if (!fs::exists(working_, ec))
        throw std::runtime_error("the run wrote no '" + working_.string() + "' to put in place as '" +
                                 destination_.string() + "'");
    const fs::path previous = sibling(destination_, ".previous");
    if (!fs::exists(fs::symlink_status(destination_, ec))) {
        renameOrThrow(working_, destination_);
        return destination_;
    }
    if (exchange(working_, destination_)) {
        // working_ now holds the earlier results.
        removeOrThrow(previous);
        renameOrThrow(working_, previous);
    } else {
        removeOrThrow(previous);
        renameOrThrow(destination_, previous);
        renameOrThrow(working_, destination_);
    }
    return destination_;
}

void RunFolder::discard() {
    std::error_code ec;
    fs::remove_all(working_, ec);
}

}  // namespace kneesim::program
