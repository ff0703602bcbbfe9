#pragma once
// LaxityLiterature: the published bands the laxity suite is judged against
// (models/studies/laxity_literature.toml, named by the study file's
// `literature` key), and the known deviations of the model from them.
//
// A band is a published mean +/- spread at one flexion angle; a value v is
//   "in band"  if mean - spread <= v <= mean + spread,
//   "lax"      if v > mean + spread (more motion than the cadavers showed),
//   "stiff"    if v < mean - spread (less motion, or motion the wrong way).
// Every laxity value is signed along its load (posterior, external and valgus
// displacements are compared as positive magnitudes in their load's direction,
// so motion against the load is "stiff"). Coupled rotation under the anterior
// force is + internal.
//
// known_outside lists the (quantity, angle) pairs where the model is outside
// its band today, with the value measured and why; the tests fail both when an
// unlisted value leaves its band and when a listed one is back in it, so the
// list stays true (knownOutsideToml prints a ready-to-paste replacement).
#include <optional>
#include <string>
#include <vector>

namespace kneesim {

enum class BandVerdict { InBand, Lax, Stiff };
/// "in band", "lax", "stiff".
const char* bandVerdictName(BandVerdict v);

/// One published band (units of its quantity).
struct LiteratureBand {
    double mean = 0, spread = 0;
    std::string source;         ///< the studies it comes from
    bool interpolated = false;  ///< no study measured this angle: between published angles
    double lower() const { return mean - spread; }
    double upper() const { return mean + spread; }
    BandVerdict classify(double value) const {
        return value > upper() ? BandVerdict::Lax : value < lower() ? BandVerdict::Stiff : BandVerdict::InBand;
    }
};

/// A quantity's bands over flexion (one table of the literature file).
struct LiteratureQuantity {
    std::string name;         ///< e.g. "ap_anterior" (laxityQuantityName)
    std::string unit;         ///< "mm", "deg", "strain", ...
    std::string description;  ///< what exactly is compared, for the summary
    std::string source;
    std::vector<double> flexion_deg, mean, spread;
    std::vector<double> interpolated_deg;  ///< angles read between published ones
};

/// A value listed as outside its band today.
struct KnownOutside {
    std::string quantity;
    double flexion_deg = 0;
    double measured = 0;
    std::string reason;
};

struct LaxityLiterature {
    std::string file;
    std::vector<LiteratureQuantity> quantities;
    std::vector<KnownOutside> knownOutside;

    /// nullptr if the file has no such quantity.
    const LiteratureQuantity* find(const std::string& quantity) const;
    /// The band of `quantity` at exactly `flexion_deg` (within 1e-6 deg); false
    /// if the file gives none there (bands are never extrapolated by the code).
    bool band(const std::string& quantity, double flexion_deg, LiteratureBand& out) const;
    /// The known_outside entry of (quantity, angle), or nullptr.
    const KnownOutside* knownOutsideAt(const std::string& quantity, double flexion_deg) const;
};

/// The quantities the laxity report classifies: "<test>_<direction>" for the
/// load tests' peaks (ap_anterior, ap_posterior, ie_internal, ie_external,
/// vv_varus, vv_valgus) and ap_coupled_rotation (internal rotation at the
/// anterior peak). The file may also hold bands other tests read
/// (passive_max_strain, contact_cop_ap, ...), one table each.
std::string laxityQuantityName(const std::string& test, int direction);
inline constexpr const char* kApCoupledRotation = "ap_coupled_rotation";

/// Read the literature file: every table is a quantity (unit, description,
/// source, flexion_deg, mean, spread: equal lengths, spread >= 0, angles
/// ascending; optional interpolated_deg, each one of flexion_deg), plus
/// [[known_outside]] entries (quantity, flexion_deg, measured, reason) naming a
/// quantity and an angle the file has. InputError naming the file, line and key.
LaxityLiterature loadLaxityLiterature(const std::string& path);

/// One classified value, as a test or the summary sees it.
struct BandCheck {
    std::string quantity;
    double flexion_deg = 0;
    double value = 0;
    bool hasBand = false;
    LiteratureBand band;
    BandVerdict verdict = BandVerdict::InBand;
    std::optional<KnownOutside> known;  ///< listed as outside today
    /// The listing is true: outside and listed, or in band and not listed.
    bool listingHolds() const { return hasBand && ((verdict != BandVerdict::InBand) == known.has_value()); }
};
BandCheck checkAgainstBand(const LaxityLiterature& lit, const std::string& quantity, double flexion_deg, double value);

/// [[known_outside]] blocks for every check outside its band (reason kept from
/// the file where listed, else "TODO: reason"), ready to paste over the file's list.
std::string knownOutsideToml(const std::vector<BandCheck>& checks);

}  // namespace kneesim
