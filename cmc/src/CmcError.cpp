#include "kneesim/CmcError.h"

#include <sstream>

namespace kneesim {

CmcError::CmcError(double time, const std::string& cause)
    : std::runtime_error([&] {
          std::ostringstream o;
          o << "CMC failed at t = " << time << " s: " << cause;
          return o.str();
      }()),
      time_(time) {}

}  // namespace kneesim
