// CSV cells as RFC 4180 writes them, for every table the project writes (runs.csv,
// summary.csv, cases.csv, photo_summary.csv, robustness.csv, ...), and a reader for tests.
//
// Numbers are written as they are (-0.05 stays -0.05). A text cell goes through csvText: a
// leading '=', '+', '-', '@', tab or CR would make a spreadsheet read the cell as a formula
// (CSV injection, OWASP), so such a cell gets a leading single quote, which spreadsheets show
// and never evaluate; a cell holding a comma, a double quote, CR or LF is then enclosed in
// double quotes, with each double quote inside doubled.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace drumseg::analysis {

// One text cell, neutralised and quoted as above.
std::string csvText(std::string_view text);

// The cells of `text` read as RFC 4180 (CRLF or LF line ends; a quoted cell may hold
// newlines). Throws std::invalid_argument on a quote inside an unquoted cell, text after a
// closing quote, or an unterminated quoted cell.
std::vector<std::vector<std::string>> parseCsv(std::string_view text);

// What csvText(text) reads back as: `text` with the single quote of a neutralised cell.
std::string csvTextReadBack(std::string_view text);

}  // namespace drumseg::analysis
