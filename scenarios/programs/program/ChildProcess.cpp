#include "program/ChildProcess.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace kneesim::program {

ChildResult runChildProcess(const std::vector<std::string>& args, bool discardStdout) {
    ChildResult r;
    if (args.empty()) {
        r.error = "no program given";
        return r;
    }
    int err[2];
    if (pipe2(err, O_CLOEXEC) != 0) {
        r.error = std::string("pipe: ") + std::strerror(errno);
        return r;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, err[1], STDERR_FILENO);  // dup2 clears FD_CLOEXEC on fd 2
    if (discardStdout) posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(err[1]);
    if (rc != 0) {
        close(err[0]);
        r.error = "cannot start '" + args[0] + "': " + std::strerror(rc);
        return r;
    }
    r.started = true;
    char buf[4096];
    for (;;) {
        const ssize_t n = read(err[0], buf, sizeof buf);
        if (n > 0)
            r.stderrText.append(buf, size_t(n));
        else if (n == 0 || errno != EINTR)
            break;
    }
    close(err[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            r.error = std::string("waitpid: ") + std::strerror(errno);
            return r;
        }
    }
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    return r;
}

}  // namespace kneesim::program
