#include "kneesim/ModelSpec.h"

namespace kneesim {

const LigamentSpec* ModelSpec::findLigament(const std::string& n) const {
    for (const auto& l : ligaments) if (l.name == n) return &l;
    return nullptr;
}
LigamentSpec* ModelSpec::findLigament(const std::string& n) {
    for (auto& l : ligaments) if (l.name == n) return &l;
    return nullptr;
}
const BodySpec* ModelSpec::findBody(const std::string& n) const {
    for (const auto& b : bodies) if (b.name == n) return &b;
    return nullptr;
}

}  // namespace kneesim
