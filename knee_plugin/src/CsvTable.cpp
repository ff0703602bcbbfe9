#include "kneesim/CsvTable.h"
#include "kneesim/DecimalNumber.h"

#include "kneesim/InputError.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace kneesim {
namespace {
std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    size_t b = s.find_last_not_of(" \t\r\n");
    return s.substr(a, b - a + 1);
}
std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
    return out;
}
}  // namespace

int CsvTable::column(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == name) return int(i);
    std::string list;
    for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
    throw InputError(source, "header", "missing column '" + name + "' (found: " + list + ")");
}

std::vector<double> CsvTable::values(const std::string& name) const {
    int c = column(name);
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r[c]);
    return v;
}

CsvTable readCsvTable(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the table file (does it exist?)");
    CsvTable t;
    t.source = path;
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        std::string s = trim(line);
        if (s.empty() || s[0] == '#') continue;
        std::vector<std::string> cells = split(s);
        if (t.columns.empty()) {
            t.columns = cells;
            continue;
        }
        if (cells.size() != t.columns.size())
            throw InputError(
                path, "line " + std::to_string(lineNo),
                "expected " + std::to_string(t.columns.size()) + " values, found " + std::to_string(cells.size()));
        std::vector<double> row;
        for (size_t i = 0; i < cells.size(); ++i) {
            const DecimalNumber v = parseDecimal(cells[i]);
            if (!v.ok() || !std::isfinite(v.value))
                throw InputError(path, "line " + std::to_string(lineNo) + ", column '" + t.columns[i] + "'",
                                 "expected a finite decimal number, found '" + cells[i] + "'");
            row.push_back(v.value);
        }
        t.rows.push_back(std::move(row));
    }
    if (t.columns.empty()) throw InputError(path, "", "empty table (expected a header row)");
    if (t.rows.empty()) throw InputError(path, "", "no data rows");
    return t;
}

}  // namespace kneesim
