#pragma once
// A format-neutral table: the numbers a module owns, with its caption and units, defined once and
// rendered by each front end (the CLI's text and CSV, the report, the studio through a Qt model).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mavrisk {

// How a cell reads at a glance; front ends choose the colours.
enum class CellTone { Plain, Good, Bad };

struct TableCell {
    std::string text;             // as shown, UTF-8
    std::optional<double> value;  // the number behind the text (CSV/JSON at full precision)
    CellTone tone = CellTone::Plain;
    std::string detail;  // a longer explanation (the studio's tooltip); may be empty
};

struct TableColumn {
    std::string label;  // "T_min"
    std::string unit;   // "s"; empty for a name, a count or a ratio
    std::string header() const { return unit.empty() ? label : label + " [" + unit + "]"; }
};

struct Table {
    std::string id;       // stable file stem: "planner_minimum_times"
    std::string title;    // short name, e.g. a tab's: "Minimum times"
    std::string caption;  // one paragraph of plain text: what the rows are, how the numbers were made
    std::vector<TableColumn> columns;
    std::vector<std::vector<TableCell>> rows;  // each as long as columns
    // Index of the row whose first cell names `name`, or -1.
    int rowNamed(const std::string& name) const;
};

// Cell makers with the formats the product uses everywhere.
TableCell textCell(std::string text, CellTone tone = CellTone::Plain);
TableCell numberCell(double value, std::string text, CellTone tone = CellTone::Plain);
TableCell generalCell(double value, int significantDigits = 4);  // "%.4g"; "—" when not finite
TableCell fixedCell(double value, int decimals);                 // "%.2f" without "-0.00"; "—" when not finite
TableCell countCell(long long value);
std::string generalText(double value, int significantDigits = 4);  // never "-0"
std::string fixedText(double value, int decimals);
// A computed value known to within ±tolerance (a solver's): "0" inside it, never "-0" or rounding
// noise such as 7.55e-15; else `decimals` decimals, a value under 1e-3 with 3 significant digits, and
// never a digit finer than the tolerance.
std::string measuredText(double value, double tolerance, int decimals = 4);
TableCell measuredCell(double value, double tolerance, int decimals = 4);

// Aligned plain text: the title on a line, the caption wrapped to `width` columns, then the header and the rows,
// each line indented by two spaces. Widths count UTF-8 code points.
std::string tableToText(const Table& table, int width = 100);
// One header row (units in the names), then the rows; numbers with 12 significant digits.
std::string tableToCsv(const Table& table);
// {"id", "title", "caption", "columns" [header...], "rows" [[number or text...]...]}; counts as integers.
nlohmann::json tableToJson(const Table& table);

}  // namespace mavrisk
