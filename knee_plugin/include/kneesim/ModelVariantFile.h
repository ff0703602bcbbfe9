#pragma once
// Writing a changed ModelSpec back to a model file: a variant file (ModelFile.h)
// whose `base` is the file the spec was read from, with the ligament changes
// made in memory since (bundles removed, parameters set) as
// `remove_ligaments` and `[ligament_overrides.BUNDLE]`. Values are written
// with 17 significant digits, so reading the file back gives the same numbers.
//
// Only ligaments can be changed in memory (ModelFile.h setLigamentParameter,
// removeLigament; the Python Model); the file written is read back and
// compared bundle by bundle, and anything else that differs from the base
// (bodies, joints, muscles, contact) is refused rather than dropped.
#include "kneesim/ModelSpec.h"

#include <string>

namespace kneesim {

/// The variant file's text for `spec` against its sourceFile (InputError if
/// the spec has no sourceFile or it cannot be read).
std::string modelVariantText(const ModelSpec& spec);

/// Write modelVariantText(spec) to `path` (atomically), read it back and check
/// that it gives spec's ligaments, bodies, joints and muscles; InputError
/// naming `path` and the first difference otherwise.
void writeModelVariant(const ModelSpec& spec, const std::string& path);

}  // namespace kneesim
