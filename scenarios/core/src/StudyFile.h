#pragma once
// Private helper of the study readers: a parsed study TOML file with located
// errors (file, line, key: knee_plugin's TomlFields.h FieldTable), the few
// typed fields the study files need beyond it, and paths relative to the file.
#include "kneesim/detail/TomlFields.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace kneesim::detail {

class StudyFile {
public:
    explicit StudyFile(const std::string& path) : path_(path) {
        if (!std::filesystem::exists(path)) throw InputError(path, "", "study file does not exist");
        root_ = std::make_unique<toml::table>(parseTomlFile(path));
        top_ = std::make_unique<FieldTable>(*root_, path, "");
    }
    const FieldTable& top() const { return *top_; }
    /// A path written in the file, relative to the file's folder.
    std::string resolve(const std::string& relative) const {
        const std::filesystem::path p(relative);
        if (p.is_absolute()) return p.lexically_normal().string();
        return (std::filesystem::path(path_).parent_path() / p).lexically_normal().string();
    }

private:
    std::string path_;
    std::unique_ptr<toml::table> root_;
    std::unique_ptr<FieldTable> top_;
};

inline std::vector<std::string> reqStringList(const FieldTable& t, const std::string& key) {
    if (!t.has(key)) t.fail(key, "missing required field (an array of strings)");
    return t.optStringList(key);
}

inline double reqInRange(const FieldTable& t, const std::string& key, double lo, double hi) {
    const double v = t.reqNumber(key);
    if (!(v >= lo && v <= hi))
        t.fail(key, "expected a number in [" + FieldTable::fmt(lo) + ", " + FieldTable::fmt(hi) + "], got " +
                        FieldTable::fmt(v));
    return v;
}

inline int reqInteger(const FieldTable& t, const std::string& key, int lo, int hi) {
    const toml::node* n = t.raw().get(key);
    if (!n) t.fail(key, "missing required field (an integer)");
    if (!n->is_integer()) t.fail(key, "expected an integer");
    const long long v = *n->value<long long>();
    if (v < lo || v > hi)
        t.fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                        std::to_string(v));
    return int(v);
}

/// An array of finite numbers, each in [lo, hi].
inline std::vector<double> reqNumberList(const FieldTable& t, const std::string& key, double lo, double hi) {
    const toml::node* n = t.raw().get(key);
    if (!n) t.fail(key, "missing required field (an array of numbers)");
    const toml::array* a = n->as_array();
    if (!a) t.fail(key, "expected an array of numbers");
    std::vector<double> out;
    for (const toml::node& e : *a) {
        if (!(e.is_floating_point() || e.is_integer())) t.fail(key, "expected an array of numbers");
        const double v = *e.value<double>();
        if (!(v >= lo && v <= hi))
            t.fail(key, "expected numbers in [" + FieldTable::fmt(lo) + ", " + FieldTable::fmt(hi) + "], got " +
                            FieldTable::fmt(v));
        out.push_back(v);
    }
    return out;
}

}  // namespace kneesim::detail
