#include "kneesim/StoTable.h"
#include "kneesim/DecimalNumber.h"

#include "kneesim/InputError.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kneesim {

StoTable::StoTable(std::string name, std::vector<std::string> labels, bool inDegrees)
    : name_(std::move(name)), labels_(std::move(labels)), inDegrees_(inDegrees) {}

void StoTable::appendRow(double time, const std::vector<double>& values) {
    if (values.size() != labels_.size())
        throw std::invalid_argument("StoTable '" + name_ + "': row has " + std::to_string(values.size()) +
                                    " values, expected " + std::to_string(labels_.size()));
    times_.push_back(time);
    rows_.push_back(values);
}

std::vector<double> StoTable::column(const std::string& label) const {
    for (size_t c = 0; c < labels_.size(); ++c)
        if (labels_[c] == label) {
            std::vector<double> v;
            v.reserve(rows_.size());
            for (const auto& r : rows_) v.push_back(r[c]);
            return v;
        }
    throw std::out_of_range("StoTable '" + name_ + "': no column '" + label + "'");
}

void writeTextFileAtomically(const std::string& path, const std::string& contents) {
    namespace fs = std::filesystem;
    fs::path p(path);
    if (p.has_parent_path()) fs::create_directories(p.parent_path());
    std::string tmp = path + ".partial";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
        out << contents;
        out.flush();
        if (!out) throw std::runtime_error("error while writing '" + tmp + "' (disk full?)");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw std::runtime_error("cannot move '" + tmp + "' to '" + path + "': " + ec.message());
}

void StoTable::write(const std::string& path) const {
    std::ostringstream o;
    o << name_ << "\nversion=1\nnRows=" << times_.size() << "\nnColumns=" << (labels_.size() + 1)
      << "\ninDegrees=" << (inDegrees_ ? "yes" : "no") << "\nendheader\ntime";
    for (const auto& l : labels_) o << '\t' << l;
    o << '\n';
    char buf[32];
    for (size_t r = 0; r < times_.size(); ++r) {
        std::snprintf(buf, sizeof buf, "%.12g", times_[r]);
        o << buf;
        for (double v : rows_[r]) {
            std::snprintf(buf, sizeof buf, "%.10g", v);
            o << '\t' << buf;
        }
        o << '\n';
    }
    writeTextFileAtomically(path, o.str());
}

StoTable readStoFile(const std::string& path, NonFiniteValues nonFinite) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the time-series file (does it exist?)");
    std::string line, name;
    int lineNo = 0;
    bool inDegrees = false, sawEnd = false;
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (lineNo == 1) name = line;
        if (line.rfind("inDegrees", 0) == 0) inDegrees = line.find("yes") != std::string::npos;
        if (line == "endheader") {
            sawEnd = true;
            break;
        }
    }
    if (!sawEnd) throw InputError(path, "header", "no 'endheader' line (expected an OpenSim .sto/.mot file)");
    if (!std::getline(in, line)) throw InputError(path, "line " + std::to_string(lineNo + 1), "missing column labels");
    ++lineNo;
    std::vector<std::string> labels;
    {
        std::istringstream ls(line);
        std::string tok;
        while (ls >> tok) labels.push_back(tok);
    }
    if (labels.size() < 2 || labels[0] != "time")
        throw InputError(path, "line " + std::to_string(lineNo), "expected column labels starting with 'time'");
    StoTable t(name, std::vector<std::string>(labels.begin() + 1, labels.end()), inDegrees);
    std::vector<double> values(labels.size() - 1);
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream ls(line);
        std::string tok;
        std::vector<double> row;
        while (ls >> tok) {
            const DecimalNumber v = parseDecimal(tok);
            if (v.problem == DecimalNumber::Problem::NotANumber)
                throw InputError(path, "line " + std::to_string(lineNo), "expected a number, found '" + tok + "'");
            if (!v.ok()) throw InputError(path, "line " + std::to_string(lineNo), v.explain(tok));
            row.push_back(v.value);
        }
        if (row.size() != labels.size())
            throw InputError(
                path, "line " + std::to_string(lineNo),
                "expected " + std::to_string(labels.size()) + " values, found " + std::to_string(row.size()));
        for (double v : row)
            if (nonFinite == NonFiniteValues::Reject && !std::isfinite(v))
                throw InputError(path, "line " + std::to_string(lineNo),
                                 "a value that is not a finite number (NaN or infinite)");
        t.appendRow(row[0], std::vector<double>(row.begin() + 1, row.end()));
    }
    if (t.numRows() == 0) throw InputError(path, "", "no data rows");
    return t;
}

}  // namespace kneesim
