#pragma once
// Report: a study's summary as one object, rendered to summary.md (for people)
// and summary.json (for programs) from the same content, so the two cannot
// disagree and no writer formats either by hand.
//   heading / paragraph   Markdown only
//   fact                  both: "label: value unit" in Markdown, key: value in
//                         JSON (an empty key: Markdown only)
//   value                 JSON only (machine fields the text says otherwise)
//   table                 both: a Markdown table (titles with units), a JSON
//                         array of row objects under its key (empty: Markdown only)
// Numbers: JSON keeps every digit (NaN, "not measured", is null); Markdown
// shows each to the significant digits it resolves (formatSignificant), so a
// summary never prints 0.0588951 deg. Keys may be dotted ("model_changes.set")
// to nest JSON objects. Paths shown in Markdown are relative to the repository
// (built-in files) or to the results folder, never a machine's absolute path.
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace kneesim {

/// v rounded to `digits` significant digits (1..17) in fixed notation, e.g.
/// 0.0588951 -> "0.0589", 1234.56 -> "1235", 0 -> "0"; "n/a" when not finite.
std::string formatSignificant(double v, int digits);

/// A path as a summary shows it: relative to the repository holding the
/// built-in models (models/...) when it is inside it, else relative to
/// `resultsDir`; the path as given when neither applies.
std::string displayPath(const std::string& path, const std::string& resultsDir);

/// A cell left out of its row's JSON object altogether (e.g. a band that does
/// not exist; "n/a" in Markdown), where std::monostate writes null.
struct ReportOmit {};

/// A table cell: a number (shown to its column's digits), a text, a yes/no,
/// nothing measured (null), or nothing at all (ReportOmit).
using ReportCell = std::variant<std::monostate, double, std::string, bool, ReportOmit>;

/// A column: `key` names it in the JSON row objects (dotted keys nest inside
/// the row; empty: Markdown only), `title` heads it in Markdown (the unit
/// appended in parentheses; empty: JSON only).
struct ReportColumn {
    std::string key;
    std::string title;
    std::string unit;  ///< "" for none
    int significantDigits = 3;
};

class Report {
public:
    Report();
    ~Report();
    Report(Report&&) noexcept;
    Report& operator=(Report&&) noexcept;

    Report& heading(const std::string& text, int level = 1);
    Report& paragraph(const std::string& text);
    Report& fact(const std::string& key, const std::string& label, double value, const std::string& unit,
                 int significantDigits = 3);
    Report& fact(const std::string& key, const std::string& label, const std::string& text);
    /// A file: JSON keeps the path as given (readers resolve it); Markdown
    /// shows displayPath(path, the folder written to) in code style.
    Report& pathFact(const std::string& key, const std::string& label, const std::string& path);
    Report& value(const std::string& key, double v);  ///< NaN: null
    Report& value(const std::string& key, int v);
    Report& value(const std::string& key, bool v);
    Report& value(const std::string& key, const std::string& v);
    Report& value(const std::string& key, const std::vector<std::string>& v);
    /// A table cell's value as a JSON value (a ReportOmit cell writes nothing).
    Report& value(const std::string& key, const ReportCell& cell);
    Report& table(const std::string& key, std::vector<ReportColumn> columns, std::vector<std::vector<ReportCell>> rows,
                  const std::string& title = "");
    /// JSON only: an array of row objects with these keys (e.g. records a
    /// reader needs that the Markdown shows otherwise).
    Report& jsonRows(const std::string& key, const std::vector<std::string>& keys,
                     const std::vector<std::vector<ReportCell>>& rows);

    /// Markdown; paths relative to resultsDir (see displayPath).
    std::string markdown(const std::string& resultsDir = "") const;
    std::string json() const;
    /// dir/<stem>.md and dir/<stem>.json, each atomically; dir must exist
    /// (a results folder that vanished is an error, not recreated).
    void write(const std::string& dir, const std::string& stem = "summary") const;

private:
    struct Data;
    std::unique_ptr<Data> d_;
};

}  // namespace kneesim
