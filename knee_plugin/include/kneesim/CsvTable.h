#pragma once
// CsvTable: a small numeric table read from a CSV file with a header row of
// column names ('#' starts a comment line). Used for spline tables (patellar
// path, kinematic-knee coupling functions). Errors name the file and line.
#include <string>
#include <vector>

namespace kneesim {

struct CsvTable {
    std::string source;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;

    /// Index of a column; throws InputError naming the file if it is absent.
    int column(const std::string& name) const;
    /// All values of one column.
    std::vector<double> values(const std::string& name) const;
};

/// Read a CSV table; every row must have one finite number per column.
CsvTable readCsvTable(const std::string& path);

}  // namespace kneesim
