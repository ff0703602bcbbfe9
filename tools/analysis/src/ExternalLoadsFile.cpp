#include "kneesim/ExternalLoadsFile.h"
#include "kneesim/DecimalNumber.h"

#include "kneesim/InputError.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

namespace kneesim {
namespace {

// Where each line starts, found once: a line number is then a binary search
// (counting newlines from the start for every element made reading a large
// file quadratic in its size).
class LineIndex {
public:
    explicit LineIndex(const std::string& text) {
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') newlines_.push_back(std::ptrdiff_t(i));
    }
    /// 1-based line of a byte offset (pugixml reports offsets); 0 for none.
    int lineAt(std::ptrdiff_t offset) const {
        if (offset < 0) return 0;
        return 1 + int(std::lower_bound(newlines_.begin(), newlines_.end(), offset) - newlines_.begin());
    }

private:
    std::vector<std::ptrdiff_t> newlines_;  // byte offsets of '\n'
};

// The children an OpenSim 4 ExternalForce may have (its properties, and the
// Force base's appliesForce / OpenSim 3's isDisabled). Anything else is a typo
// that OpenSim would refuse too, never a default silently taken.
constexpr const char* kExternalForceChildren[] = {
    "applied_to_body",  "force_expressed_in_body", "point_expressed_in_body", "force_identifier",
    "point_identifier", "torque_identifier",       "data_source_name",        "appliesForce",
    "isDisabled"};

std::string trimmed(const std::string& s) {
    const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
    const auto b = std::find_if(s.begin(), s.end(), notSpace);
    const auto e = std::find_if(s.rbegin(), s.rend(), notSpace).base();
    return b < e ? std::string(b, e) : std::string();
}

// The trimmed text of a child element; empty when the child is absent or empty.
std::string childText(const pugi::xml_node& node, const char* name) {
    return trimmed(node.child(name).text().get());
}

class Parser {
public:
    Parser(const std::string& text, std::string origin) : text_(text), lines_(text), origin_(std::move(origin)) {}

    ExternalLoadsFile parse() {
        pugi::xml_document doc;
        const pugi::xml_parse_result r = doc.load_buffer(text_.data(), text_.size());
        if (!r)
            throw InputError(origin_, "line " + std::to_string(lines_.lineAt(r.offset)),
                             std::string("not an XML document (") + r.description() +
                                 "); expected an OpenSim ExternalLoads .xml file");
        const pugi::xml_node loads = findExternalLoads(doc);
        ExternalLoadsFile f;
        f.source = origin_;
        std::map<std::string, int> lineOfName;
        std::map<std::pair<std::string, std::string>, size_t> plateOf;  // (body, force columns) -> entry
        for (const pugi::xml_node& node : loads.child("objects").children("ExternalForce")) {
            ExternalForceEntry e = entry(node);
            const auto [it, isNew] = lineOfName.emplace(e.name, e.line);
            if (!isNew)
                throw InputError(origin_, where(node, e.name),
                                 "a second ExternalForce named '" + e.name + "' (the first is at line " +
                                     std::to_string(it->second) + "); names must be unique");
            // Two entries reading the same force columns onto one body apply
            // that plate's load twice.
            const auto [first, isNewPlate] =
                plateOf.emplace(std::pair{e.appliedToBody, e.forceIdentifier}, f.forces.size());
            if (!isNewPlate) {
                const ExternalForceEntry& other = f.forces[first->second];
                throw InputError(origin_, where(node, e.name),
                                 "applies the force columns '" + e.forceIdentifier + "' to '" + e.appliedToBody +
                                     "' a second time (ExternalForce '" + other.name + "' at line " +
                                     std::to_string(other.line) + " already does): the load would count twice");
            }
            f.forces.push_back(std::move(e));
        }
        // ExternalForce elements outside <objects> would be ignored by OpenSim too;
        // saying so beats dropping a plate silently.
        if (const pugi::xml_node stray = loads.child("ExternalForce"))
            throw InputError(origin_, where(stray, stray.attribute("name").value()),
                             "an ExternalForce directly under <ExternalLoads>; OpenSim expects it inside <objects>");
        f.datafile = childText(loads, "datafile");
        f.modelKinematicsFile = childText(loads, "external_loads_model_kinematics_file");
        const pugi::xml_node cutoff = loads.child("lowpass_cutoff_frequency_for_load_kinematics");
        if (cutoff) f.lowpassCutoffForLoadKinematics_Hz = number(cutoff);
        return f;
    }

private:
    pugi::xml_node findExternalLoads(const pugi::xml_document& doc) const {
        // OpenSim writes <OpenSimDocument><ExternalLoads>; older files have
        // <ExternalLoads> at the root.
        pugi::xml_node root = doc.document_element();
        pugi::xml_node parent = std::string(root.name()) == "OpenSimDocument" ? root : pugi::xml_node(doc);
        pugi::xml_node loads = parent.child("ExternalLoads");
        if (!loads)
            throw InputError(origin_, root ? "line " + std::to_string(line(root)) + ": <" + root.name() + ">" : "",
                             "no <ExternalLoads> element (expected <OpenSimDocument><ExternalLoads>...)");
        if (loads.next_sibling("ExternalLoads"))
            throw InputError(origin_, "line " + std::to_string(line(loads.next_sibling("ExternalLoads"))),
                             "a second <ExternalLoads> element; expected one per file");
        return loads;
    }

    ExternalForceEntry entry(const pugi::xml_node& node) const {
        ExternalForceEntry e;
        e.line = line(node);
        e.name = trimmed(node.attribute("name").value());
        if (e.name.empty())
            throw InputError(origin_, where(node, ""),
                             "an ExternalForce without a name attribute (expected name=\"...\")");
        for (const pugi::xml_node& child : node.children()) {
            if (child.type() != pugi::node_element) continue;
            const std::string n = child.name();
            if (std::none_of(std::begin(kExternalForceChildren), std::end(kExternalForceChildren),
                             [&](const char* k) { return n == k; }))
                throw InputError(origin_, "line " + std::to_string(line(child)) + ": <" + n + ">",
                                 "not a property of ExternalForce '" + e.name +
                                     "' (expected applied_to_body, force_expressed_in_body, point_expressed_in_body, "
                                     "force_identifier, point_identifier, torque_identifier or data_source_name)");
        }
        e.appliedToBody = childText(node, "applied_to_body");
        if (e.appliedToBody.empty())
            throw InputError(origin_, where(node, e.name),
                             "no <applied_to_body> (expected the name of the body the load acts on, e.g. calcn_r)");
        e.forceIdentifier = childText(node, "force_identifier");
        if (e.forceIdentifier.empty())
            throw InputError(origin_, where(node, e.name),
                             "no <force_identifier> (expected the force columns' prefix, e.g. ground_force_vx/vy/vz "
                             "-> ground_force_v)");
        e.forceExpressedInBody = childText(node, "force_expressed_in_body");
        if (e.forceExpressedInBody.empty()) e.forceExpressedInBody = "ground";
        e.pointExpressedInBody = childText(node, "point_expressed_in_body");
        if (e.pointExpressedInBody.empty()) e.pointExpressedInBody = "ground";
        e.pointIdentifier = childText(node, "point_identifier");
        e.torqueIdentifier = childText(node, "torque_identifier");
        e.dataSourceName = childText(node, "data_source_name");
        return e;
    }

    double number(const pugi::xml_node& node) const {
        const std::string s = trimmed(node.text().get());
        if (s.empty()) return -1.0;  // OpenSim's default for an empty element: no filtering
        const DecimalNumber parsed = parseDecimal(s);
        const double v = parsed.value;
        if (!parsed.ok() || !std::isfinite(v))
            throw InputError(origin_, "line " + std::to_string(line(node)) + ": <" + node.name() + ">",
                             "expected a number (Hz; negative for no filtering), found '" + s + "'");
        return v;
    }

    int line(const pugi::xml_node& node) const { return lines_.lineAt(node.offset_debug()); }
    std::string where(const pugi::xml_node& node, const std::string& name) const {
        return "line " + std::to_string(line(node)) + ": ExternalForce" + (name.empty() ? "" : " '" + name + "'");
    }

    const std::string& text_;
    LineIndex lines_;
    std::string origin_;
};

}  // namespace

std::string ExternalLoadsFile::datafilePath() const {
    if (datafile.empty()) return "";
    const std::filesystem::path d(datafile);
    if (d.is_absolute()) return datafile;
    return (std::filesystem::path(source).parent_path() / d).lexically_normal().string();
}

std::vector<const ExternalForceEntry*> ExternalLoadsFile::forcesOnBody(const std::string& body) const {
    std::vector<const ExternalForceEntry*> out;
    for (const ExternalForceEntry& e : forces)
        if (e.appliedToBody == body) out.push_back(&e);
    return out;
}

ExternalLoadsFile parseExternalLoads(const std::string& text, const std::string& origin) {
    return Parser(text, origin).parse();
}

ExternalLoadsFile readExternalLoadsFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the ExternalLoads file (does it exist?)");
    std::ostringstream text;
    text << in.rdbuf();
    return parseExternalLoads(text.str(), path);
}

}  // namespace kneesim
