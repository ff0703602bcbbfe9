#include "kneesim/Report.h"

#include "kneesim/ModelFile.h"
#include "kneesim/StoTable.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace kneesim {

namespace fs = std::filesystem;

std::string formatSignificant(double v, int digits) {
    if (!std::isfinite(v)) return "n/a";
    if (digits < 1 || digits > 17) throw std::invalid_argument("formatSignificant: digits must be 1..17");
    if (v == 0) return "0";
    const int magnitude = int(std::floor(std::log10(std::abs(v))));
    const int decimals = std::max(0, digits - 1 - magnitude);
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    std::string s = b;
    if (s == "-0") s = "0";
    return s;
}

std::string displayPath(const std::string& path, const std::string& resultsDir) {
    if (path.empty()) return path;
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    if (ec) return path;
    auto inside = [](const fs::path& file, const fs::path& root) {
        const fs::path rel = file.lexically_relative(root);
        return !rel.empty() && *rel.begin() != "..";
    };
    // The repository (or install prefix) holding the built-in models: show
    // models/... as a user of any checkout would find it.
    const fs::path models = fs::weakly_canonical(fs::absolute(defaultModelDirectory()), ec);
    if (!ec && inside(p, models)) return (fs::path("models") / p.lexically_relative(models)).generic_string();
    if (!resultsDir.empty()) {
        const fs::path out = fs::weakly_canonical(fs::absolute(resultsDir), ec);
        if (!ec) {
            const fs::path rel = p.lexically_relative(out);
            if (!rel.empty()) return rel.generic_string();
        }
    }
    return path;
}

namespace {

struct Block {
    enum Kind { Heading, Paragraph, Fact, Table } kind;
    int level = 1;
    std::string text, key, label, unit;
    double number = 0;
    int digits = 3;
    bool isNumber = false, isPath = false;
    std::vector<ReportColumn> columns;
    std::vector<std::vector<ReportCell>> rows;
};

// The JSON node a dotted key names (objects created on the way).
nlohmann::json& at(nlohmann::json& root, const std::string& key) {
    nlohmann::json* node = &root;
    size_t from = 0;
    while (true) {
        const size_t dot = key.find('.', from);
        const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        if (part.empty()) throw std::invalid_argument("Report: empty part in key '" + key + "'");
        node = &(*node)[part];
        if (dot == std::string::npos) return *node;
        from = dot + 1;
    }
}

nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json cellJson(const ReportCell& cell) {
    if (const double* x = std::get_if<double>(&cell)) return number(*x);
    if (const std::string* t = std::get_if<std::string>(&cell)) return *t;
    if (const bool* b = std::get_if<bool>(&cell)) return *b;
    return nullptr;
}

std::string cellText(const ReportCell& cell, int digits) {
    if (const double* x = std::get_if<double>(&cell)) return formatSignificant(*x, digits);
    if (const std::string* t = std::get_if<std::string>(&cell)) return *t;
    if (const bool* b = std::get_if<bool>(&cell)) return *b ? "yes" : "no";
    return "n/a";
}

std::string withUnit(const std::string& value, const std::string& unit) {
    return unit.empty() || value == "n/a" ? value : value + " " + unit;
}

}  // namespace

struct Report::Data {
    std::vector<Block> blocks;
    nlohmann::json json = nlohmann::json::object();
};

Report::Report() : d_(std::make_unique<Data>()) {}
Report::~Report() = default;
Report::Report(Report&&) noexcept = default;
Report& Report::operator=(Report&&) noexcept = default;

Report& Report::heading(const std::string& text, int level) {
    Block b{Block::Heading};
    b.text = text;
    b.level = std::max(1, std::min(6, level));
    d_->blocks.push_back(b);
    return *this;
}

Report& Report::paragraph(const std::string& text) {
    Block b{Block::Paragraph};
    b.text = text;
    d_->blocks.push_back(b);
    return *this;
}

Report& Report::fact(const std::string& key, const std::string& label, double value, const std::string& unit,
                     int significantDigits) {
    Block b{Block::Fact};
    b.key = key;
    b.label = label;
    b.number = value;
    b.unit = unit;
    b.digits = significantDigits;
    b.isNumber = true;
    d_->blocks.push_back(b);
    if (!key.empty()) at(d_->json, key) = number(value);
    return *this;
}

Report& Report::fact(const std::string& key, const std::string& label, const std::string& text) {
    Block b{Block::Fact};
    b.key = key;
    b.label = label;
    b.text = text;
    d_->blocks.push_back(b);
    if (!key.empty()) at(d_->json, key) = text;
    return *this;
}

Report& Report::pathFact(const std::string& key, const std::string& label, const std::string& path) {
    fact(key, label, path);
    d_->blocks.back().isPath = true;
    return *this;
}

Report& Report::value(const std::string& key, double v) {
    at(d_->json, key) = number(v);
    return *this;
}
Report& Report::value(const std::string& key, int v) {
    at(d_->json, key) = v;
    return *this;
}
Report& Report::value(const std::string& key, bool v) {
    at(d_->json, key) = v;
    return *this;
}
Report& Report::value(const std::string& key, const std::string& v) {
    at(d_->json, key) = v;
    return *this;
}
Report& Report::value(const std::string& key, const std::vector<std::string>& v) {
    at(d_->json, key) = v;
    return *this;
}

namespace {

// Rows as an array of objects: cell c under keys[c] (dotted keys nest; an
// empty key or a ReportOmit cell is left out). `what` names the caller in the
// error for a row of the wrong width.
nlohmann::json rowObjects(const std::vector<std::string>& keys, const std::vector<std::vector<ReportCell>>& rows,
                          const std::string& what) {
    nlohmann::json array = nlohmann::json::array();
    for (const auto& row : rows) {
        if (row.size() != keys.size())
            throw std::invalid_argument(what + ": a row has " + std::to_string(row.size()) + " cells for " +
                                        std::to_string(keys.size()) + " columns");
        nlohmann::json o = nlohmann::json::object();
        for (size_t c = 0; c < keys.size(); ++c)
            if (!keys[c].empty() && !std::holds_alternative<ReportOmit>(row[c])) at(o, keys[c]) = cellJson(row[c]);
        array.push_back(o);
    }
    return array;
}

}  // namespace

Report& Report::table(const std::string& key, std::vector<ReportColumn> columns,
                      std::vector<std::vector<ReportCell>> rows, const std::string& title) {
    std::vector<std::string> keys;
    for (const ReportColumn& c : columns) keys.push_back(c.key);
    const nlohmann::json array = rowObjects(keys, rows, "Report::table '" + key + "'");
    if (!key.empty()) at(d_->json, key) = array;
    Block b{Block::Table};
    b.key = key;
    b.text = title;
    b.columns = std::move(columns);
    b.rows = std::move(rows);
    d_->blocks.push_back(std::move(b));
    return *this;
}

Report& Report::jsonRows(const std::string& key, const std::vector<std::string>& keys,
                         const std::vector<std::vector<ReportCell>>& rows) {
    at(d_->json, key) = rowObjects(keys, rows, "Report::jsonRows '" + key + "'");
    return *this;
}

Report& Report::value(const std::string& key, const ReportCell& cell) {
    if (!std::holds_alternative<ReportOmit>(cell)) at(d_->json, key) = cellJson(cell);
    return *this;
}

std::string Report::markdown(const std::string& resultsDir) const {
    std::ostringstream md;
    const std::vector<Block>& blocks = d_->blocks;
    for (size_t i = 0; i < blocks.size(); ++i) {
        const Block& b = blocks[i];
        switch (b.kind) {
            case Block::Heading:
                md << std::string(size_t(b.level), '#') << " " << b.text << "\n\n";
                break;
            case Block::Paragraph:
                md << b.text << "\n\n";
                break;
            case Block::Fact: {
                std::string v = b.isNumber ? withUnit(formatSignificant(b.number, b.digits), b.unit)
                                           : (b.isPath ? "`" + displayPath(b.text, resultsDir) + "`" : b.text);
                md << b.label << ": " << v;
                const bool lastOfGroup = i + 1 == blocks.size() || blocks[i + 1].kind != Block::Fact;
                md << (lastOfGroup ? "\n\n" : "  \n");
                break;
            }
            case Block::Table: {
                if (!b.text.empty()) md << b.text << "\n\n";
                std::vector<size_t> shown;  // the columns with a title
                for (size_t c = 0; c < b.columns.size(); ++c)
                    if (!b.columns[c].title.empty()) shown.push_back(c);
                md << "|";
                for (size_t c : shown)
                    md << " " << b.columns[c].title << (b.columns[c].unit.empty() ? "" : " (" + b.columns[c].unit + ")")
                       << " |";
                md << "\n|";
                for (size_t k = 0; k < shown.size(); ++k) md << "---|";
                md << "\n";
                for (const auto& row : b.rows) {
                    md << "|";
                    for (size_t c : shown) md << " " << cellText(row[c], b.columns[c].significantDigits) << " |";
                    md << "\n";
                }
                md << "\n";
                break;
            }
        }
    }
    std::string s = md.str();
    while (s.size() >= 2 && s[s.size() - 1] == '\n' && s[s.size() - 2] == '\n') s.pop_back();
    return s;
}

std::string Report::json() const {
    return d_->json.dump(2) + "\n";
}

void Report::write(const std::string& dir, const std::string& stem) const {
    if (!fs::is_directory(dir))
        throw std::runtime_error("the results folder '" + dir + "' does not exist (removed while the run wrote it?)");
    writeTextFileAtomically((fs::path(dir) / (stem + ".md")).string(), markdown(dir));
    writeTextFileAtomically((fs::path(dir) / (stem + ".json")).string(), json());
}

}  // namespace kneesim
