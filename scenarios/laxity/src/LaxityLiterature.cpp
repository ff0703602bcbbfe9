#include "kneesim/LaxityLiterature.h"

#include "StudyFile.h"

#include "kneesim/InputError.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace kneesim {
namespace {
constexpr double kSameAngle_deg = 1e-6;

bool sameAngle(double a, double b) {
    return std::abs(a - b) <= kSameAngle_deg;
}

LiteratureQuantity readQuantity(const detail::FieldTable& t, const std::string& name) {
    t.allowOnly({"unit", "description", "source", "flexion_deg", "mean", "spread", "interpolated_deg"});
    LiteratureQuantity q;
    q.name = name;
    q.unit = t.reqString("unit");
    q.description = t.reqString("description");
    q.source = t.reqString("source");
    q.flexion_deg = detail::reqNumberList(t, "flexion_deg", 0.0, 120.0);
    q.mean = detail::reqNumberList(t, "mean", -1e6, 1e6);
    q.spread = detail::reqNumberList(t, "spread", 0.0, 1e6);
    if (q.flexion_deg.empty()) t.fail("flexion_deg", "expected at least one angle");
    if (q.mean.size() != q.flexion_deg.size())
        t.fail("mean", "expected one value per flexion angle (" + std::to_string(q.flexion_deg.size()) + "), got " +
                           std::to_string(q.mean.size()));
    if (q.spread.size() != q.flexion_deg.size())
        t.fail("spread", "expected one value per flexion angle (" + std::to_string(q.flexion_deg.size()) + "), got " +
                             std::to_string(q.spread.size()));
    for (size_t i = 1; i < q.flexion_deg.size(); ++i)
        if (!(q.flexion_deg[i] > q.flexion_deg[i - 1])) t.fail("flexion_deg", "expected ascending angles");
    if (t.has("interpolated_deg")) {
        q.interpolated_deg = detail::reqNumberList(t, "interpolated_deg", 0.0, 120.0);
        for (double a : q.interpolated_deg) {
            bool found = false;
            for (double f : q.flexion_deg) found |= sameAngle(a, f);
            if (!found)
                t.fail("interpolated_deg", "angle " + detail::FieldTable::fmt(a) + " is not one of flexion_deg");
        }
    }
    return q;
}
}  // namespace

const char* bandVerdictName(BandVerdict v) {
    switch (v) {
        case BandVerdict::InBand:
            return "in band";
        case BandVerdict::Lax:
            return "lax";
        case BandVerdict::Stiff:
            return "stiff";
    }
    return "?";
}

std::string laxityQuantityName(const std::string& test, int direction) {
    if (test == "ap") return direction > 0 ? "ap_anterior" : "ap_posterior";
    if (test == "ie") return direction > 0 ? "ie_internal" : "ie_external";
    if (test == "vv") return direction > 0 ? "vv_varus" : "vv_valgus";
    return test;
}

const LiteratureQuantity* LaxityLiterature::find(const std::string& quantity) const {
    for (const LiteratureQuantity& q : quantities)
        if (q.name == quantity) return &q;
    return nullptr;
}

bool LaxityLiterature::band(const std::string& quantity, double flexion_deg, LiteratureBand& out) const {
    const LiteratureQuantity* q = find(quantity);
    if (!q) return false;
    for (size_t i = 0; i < q->flexion_deg.size(); ++i) {
        if (!sameAngle(q->flexion_deg[i], flexion_deg)) continue;
        out.mean = q->mean[i];
        out.spread = q->spread[i];
        out.source = q->source;
        out.interpolated = false;
        for (double a : q->interpolated_deg) out.interpolated |= sameAngle(a, flexion_deg);
        return true;
    }
    return false;
}

const KnownOutside* LaxityLiterature::knownOutsideAt(const std::string& quantity, double flexion_deg) const {
    for (const KnownOutside& k : knownOutside)
        if (k.quantity == quantity && sameAngle(k.flexion_deg, flexion_deg)) return &k;
    return nullptr;
}

LaxityLiterature loadLaxityLiterature(const std::string& path) {
    const detail::StudyFile file(path);
    const detail::FieldTable& top = file.top();
    LaxityLiterature lit;
    lit.file = path;
    for (auto&& [key, node] : top.raw()) {
        const std::string name(key.str());
        if (name == "known_outside") continue;
        if (!node.is_table()) top.fail(name, "expected a table (one quantity's bands) or [[known_outside]] blocks");
        lit.quantities.push_back(readQuantity(top.reqTable(name), name));
    }
    for (const detail::FieldTable& k : top.tableArray("known_outside")) {
        k.allowOnly({"quantity", "flexion_deg", "measured", "reason"});
        KnownOutside e;
        e.quantity = k.reqString("quantity");
        e.flexion_deg = k.reqNumber("flexion_deg");
        e.measured = k.reqNumber("measured");
        e.reason = k.reqString("reason");
        LiteratureBand b;
        if (!lit.find(e.quantity)) k.fail("quantity", "no table [" + e.quantity + "] in this file");
        if (!lit.band(e.quantity, e.flexion_deg, b))
            k.fail("flexion_deg",
                   "[" + e.quantity + "] has no band at " + detail::FieldTable::fmt(e.flexion_deg) + " deg");
        if (lit.knownOutsideAt(e.quantity, e.flexion_deg))
            k.fail("flexion_deg", "listed twice: " + e.quantity + " at " + detail::FieldTable::fmt(e.flexion_deg));
        lit.knownOutside.push_back(e);
    }
    return lit;
}

BandCheck checkAgainstBand(const LaxityLiterature& lit, const std::string& quantity, double flexion_deg, double value) {
    BandCheck c;
    c.quantity = quantity;
    c.flexion_deg = flexion_deg;
    c.value = value;
    c.hasBand = lit.band(quantity, flexion_deg, c.band);
    c.verdict = c.hasBand ? c.band.classify(value) : BandVerdict::InBand;
    // A peak never reached (NaN) compares false both ways; it is no motion
    // along the load measured, so "stiff", never "in band".
    if (c.hasBand && !std::isfinite(value)) c.verdict = BandVerdict::Stiff;
    if (const KnownOutside* k = lit.knownOutsideAt(quantity, flexion_deg)) c.known = *k;
    return c;
}

std::string knownOutsideToml(const std::vector<BandCheck>& checks) {
    std::ostringstream o;
    for (const BandCheck& c : checks) {
        if (!c.hasBand || c.verdict == BandVerdict::InBand) continue;
        char num[64];
        std::snprintf(num, sizeof num, "%.3g", c.value);
        std::string reason = c.known ? c.known->reason : std::string("TODO: ") + bandVerdictName(c.verdict) + ", why";
        for (size_t i = reason.find('"'); i != std::string::npos; i = reason.find('"', i)) reason.replace(i, 1, "'");
        o << "[[known_outside]]\nquantity = \"" << c.quantity << "\"\nflexion_deg = " << c.flexion_deg
          << "\nmeasured = " << num << "\nreason = \"" << reason << "\"\n\n";
    }
    return o.str();
}

}  // namespace kneesim
