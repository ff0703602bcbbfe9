#pragma once
// CmcError: a control window that cannot be solved or integrated. what() names
// the time and the cause ("CMC failed at t = 0.49 s: static optimization:
// infeasible ..."); the windows computed before it stay with the caller.
#include <stdexcept>
#include <string>

namespace kneesim {

class CmcError : public std::runtime_error {
public:
    CmcError(double time, const std::string& cause);
    double time() const { return time_; }

private:
    double time_;
};

}  // namespace kneesim
