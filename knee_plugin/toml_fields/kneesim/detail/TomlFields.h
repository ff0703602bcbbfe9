#pragma once
// Typed, located access to TOML fields, so every error names the file, line
// and field path and what was expected. Shared by the readers of model files
// (knee_plugin) and of study files (scenarios) through the build-only target
// knee_plugin_toml_fields; not installed, not part of any public interface.
#include "kneesim/InputError.h"

#include <SimTKcommon.h>
#include <toml++/toml.h>

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace kneesim::detail {

inline std::string lineOf(const toml::node* n) {
    if (!n) return "";
    const auto& src = n->source();
    if (src.begin.line == 0) return "";
    return "line " + std::to_string(src.begin.line);
}

/// Parse a TOML file; invalid TOML is an InputError naming the file and line.
inline toml::table parseTomlFile(const std::string& path) {
    try {
        return toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw InputError(path, "line " + std::to_string(e.source().begin.line),
                         "not valid TOML: " + std::string(e.description()));
    }
}

/// A TOML table plus where it is: the file and its field path ("ligaments[2]").
class FieldTable {
public:
    FieldTable(const toml::table& t, std::string file, std::string path)
        : t_(t), file_(std::move(file)), path_(std::move(path)) {}

    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }
    const toml::table& raw() const { return t_; }

    std::string fieldPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    std::string where(const std::string& key) const {
        const toml::node* n = t_.get(key);
        std::string line = lineOf(n ? n : static_cast<const toml::node*>(&t_));
        std::string fp = fieldPath(key);
        return line.empty() ? fp : line + ", " + fp;
    }
    [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
        throw InputError(file_, where(key), problem);
    }

    bool has(const std::string& key) const { return t_.contains(key); }

    /// The same table under a more readable path, e.g. "ligaments.aACL".
    FieldTable renamed(std::string path) const { return FieldTable(t_, file_, std::move(path)); }

    /// Reject keys that are not in `allowed` (typos must not pass silently).
    void allowOnly(std::initializer_list<const char*> allowed) const {
        allowOnly(std::vector<std::string>(allowed.begin(), allowed.end()));
    }
    /// The same with names known only at run time (e.g. a list the file gives).
    void allowOnly(const std::vector<std::string>& allowed) const {
        for (auto&& [k, node] : t_) {
            bool ok = false;
            for (const std::string& a : allowed)
                if (k.str() == a) {
                    ok = true;
                    break;
                }
            if (!ok) {
                std::string list;
                for (const std::string& a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
                std::string line = lineOf(&node);
                throw InputError(file_, (line.empty() ? "" : line + ", ") + fieldPath(std::string(k.str())),
                                 "unknown field (expected one of: " + list + ")");
            }
        }
    }

    std::string reqString(const std::string& key) const {
        auto v = optString(key);
        if (!v) fail(key, has(key) ? "expected a string" : "missing required field (a string)");
        return *v;
    }
    std::optional<std::string> optString(const std::string& key) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        if (!n->is_string()) fail(key, "expected a string");
        return n->value<std::string>();
    }
    double reqNumber(const std::string& key) const {
        if (!has(key)) fail(key, "missing required field (a number)");
        return *optNumber(key);
    }
    std::optional<double> optNumber(const std::string& key) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        if (!(n->is_floating_point() || n->is_integer())) fail(key, "expected a number");
        double v = *n->value<double>();
        if (!std::isfinite(v)) fail(key, "expected a finite number");
        return v;
    }
    double number(const std::string& key, double dflt) const {
        auto v = optNumber(key);
        return v ? *v : dflt;
    }
    double reqPositive(const std::string& key) const {
        double v = reqNumber(key);
        if (!(v > 0)) fail(key, "expected a positive number, got " + fmt(v));
        return v;
    }
    double reqNonNegative(const std::string& key) const {
        double v = reqNumber(key);
        if (v < 0) fail(key, "expected a non-negative number, got " + fmt(v));
        return v;
    }
    SimTK::Vec3 reqVec3(const std::string& key) const {
        if (!has(key)) fail(key, "missing required field (an array of 3 numbers)");
        return *optVec3(key);
    }
    std::optional<SimTK::Vec3> optVec3(const std::string& key) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        const toml::array* a = n->as_array();
        if (!a || a->size() != 3) fail(key, "expected an array of 3 numbers");
        SimTK::Vec3 v;
        for (int i = 0; i < 3; ++i) {
            const toml::node& e = *a->get(i);
            if (!(e.is_floating_point() || e.is_integer()))
                fail(key, "expected an array of 3 numbers (element " + std::to_string(i) + " is not a number)");
            v[i] = *e.value<double>();
            if (!std::isfinite(v[i])) fail(key, "expected an array of 3 finite numbers");
        }
        return v;
    }
    std::vector<std::string> optStringList(const std::string& key) const {
        std::vector<std::string> out;
        const toml::node* n = t_.get(key);
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(key, "expected an array of strings");
        for (const toml::node& e : *a) {
            if (!e.is_string()) fail(key, "expected an array of strings");
            out.push_back(*e.value<std::string>());
        }
        return out;
    }
    FieldTable reqTable(const std::string& key) const {
        const toml::node* n = t_.get(key);
        if (!n) fail(key, "missing required table");
        if (!n->is_table()) fail(key, "expected a table");
        return FieldTable(*n->as_table(), file_, fieldPath(key));
    }
    std::optional<FieldTable> optTable(const std::string& key) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        if (!n->is_table()) fail(key, "expected a table");
        return FieldTable(*n->as_table(), file_, fieldPath(key));
    }
    /// An array of tables ([[key]] blocks); element paths read "key[i]".
    std::vector<FieldTable> tableArray(const std::string& key) const {
        std::vector<FieldTable> out;
        const toml::node* n = t_.get(key);
        if (!n) return out;
        const toml::array* a = n->as_array();
        if (!a) fail(key, "expected an array of tables ([[" + key + "]] blocks)");
        for (size_t i = 0; i < a->size(); ++i) {
            const toml::table* t = a->get(i)->as_table();
            if (!t) fail(key, "expected an array of tables ([[" + key + "]] blocks)");
            out.emplace_back(*t, file_, fieldPath(key) + "[" + std::to_string(i) + "]");
        }
        return out;
    }

    static std::string fmt(double v) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", v);
        return buf;
    }

private:
    const toml::table& t_;
    std::string file_, path_;
};

}  // namespace kneesim::detail
