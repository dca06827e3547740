#include "core/base/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mavrisk {

int Table::rowNamed(const std::string& name) const {
    for (std::size_t r = 0; r < rows.size(); ++r)
        if (!rows[r].empty() && rows[r].front().text == name) return static_cast<int>(r);
    return -1;
}

std::string generalText(double value, int significantDigits) {
    if (!std::isfinite(value)) return "—";
    if (value == 0) return "0";  // also -0.0
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", significantDigits, value);
    return buf;
}

std::string measuredText(double value, double tolerance, int decimals) {
    if (!std::isfinite(value)) return "—";
    if (std::abs(value) <= tolerance) return "0";
    // The last decimal the tolerance still resolves (1e-6: the 6th).
    const int resolved = tolerance > 0 ? static_cast<int>(std::floor(-std::log10(tolerance) + 1e-9)) : 17;
    if (std::abs(value) >= 1e-3) return fixedText(value, std::clamp(resolved, 0, decimals));
    const int leading = static_cast<int>(std::floor(std::log10(std::abs(value))));  // -5 for 2.5e-05
    return generalText(value, std::clamp(resolved + leading + 1, 1, 3));
}

std::string fixedText(double value, int decimals) {
    if (!std::isfinite(value)) return "—";
    if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0;  // no "-0.00"
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return buf;
}

TableCell textCell(std::string text, CellTone tone) { return TableCell{std::move(text), std::nullopt, tone, {}}; }
TableCell numberCell(double value, std::string text, CellTone tone) {
    return TableCell{std::move(text), value, tone, {}};
}
TableCell generalCell(double value, int significantDigits) {
    return numberCell(value, generalText(value, significantDigits));
}
TableCell fixedCell(double value, int decimals) { return numberCell(value, fixedText(value, decimals)); }
TableCell measuredCell(double value, double tolerance, int decimals) {
    return numberCell(value, measuredText(value, tolerance, decimals));
}
TableCell countCell(long long value) { return numberCell(static_cast<double>(value), std::to_string(value)); }

namespace {

std::size_t codePoints(const std::string& s) {
    return static_cast<std::size_t>(
        std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string wrapped(const std::string& text, std::size_t width) {
    std::istringstream words(text);
    std::string word, line, out;
    while (words >> word) {
        if (!line.empty() && codePoints(line) + 1 + codePoints(word) > width) {
            out += line + "\n";
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty()) out += line + "\n";
    return out;
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string fullPrecision(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return buf;
}

}  // namespace

std::string tableToText(const Table& t, int width) {
    std::vector<std::size_t> widths(t.columns.size(), 0);
    for (std::size_t c = 0; c < t.columns.size(); ++c) widths[c] = codePoints(t.columns[c].header());
    for (const auto& row : t.rows)
        for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c)
            widths[c] = std::max(widths[c], codePoints(row[c].text));
    auto line = [&](const std::vector<std::string>& cells) {
        std::string out = " ";
        for (std::size_t c = 0; c < cells.size(); ++c) {
            out += " " + cells[c];
            if (c + 1 < cells.size())
                out += std::string(widths[c] - std::min(widths[c], codePoints(cells[c])) + 1, ' ');
        }
        return out + "\n";
    };
    std::string out = t.title.empty() ? std::string() : t.title + "\n";
    out += wrapped(t.caption, static_cast<std::size_t>(std::max(20, width)));
    std::vector<std::string> header;
    for (const TableColumn& c : t.columns) header.push_back(c.header());
    out += line(header);
    for (const auto& row : t.rows) {
        std::vector<std::string> cells;
        for (const TableCell& c : row) cells.push_back(c.text);
        out += line(cells);
    }
    return out;
}

std::string tableToCsv(const Table& t) {
    std::string out;
    for (std::size_t c = 0; c < t.columns.size(); ++c) out += (c ? "," : "") + csvField(t.columns[c].header());
    out += "\n";
    for (const auto& row : t.rows) {
        for (std::size_t c = 0; c < row.size(); ++c)
            out += (c ? "," : "") + (row[c].value ? fullPrecision(*row[c].value) : csvField(row[c].text));
        out += "\n";
    }
    return out;
}

nlohmann::json tableToJson(const Table& t) {
    nlohmann::json columns = nlohmann::json::array(), rows = nlohmann::json::array();
    for (const TableColumn& c : t.columns) columns.push_back(c.header());
    for (const auto& row : t.rows) {
        nlohmann::json r = nlohmann::json::array();
        for (const TableCell& c : row) {
            if (!c.value)
                r.push_back(c.text);
            else if (!std::isfinite(*c.value))
                r.push_back(nullptr);
            else if (std::floor(*c.value) == *c.value && std::abs(*c.value) < 1e15)
                r.push_back(static_cast<long long>(*c.value));  // counts stay integers
            else
                r.push_back(*c.value);
        }
        rows.push_back(r);
    }
    return {{"id", t.id}, {"title", t.title}, {"caption", t.caption}, {"columns", columns}, {"rows", rows}};
}

}  // namespace mavrisk
