#include "study/analysis/csv.h"

#include <stdexcept>

namespace drumseg::analysis {

namespace {

bool startsLikeAFormula(std::string_view text) {
  return !text.empty() && std::string_view("=+-@\t\r").find(text.front()) != std::string_view::npos;
}

}  // namespace

std::string csvTextReadBack(std::string_view text) {
  // (append() rather than + : GCC 12 warns falsely on `"x" + std::string`, bug 105329)
  return std::string(startsLikeAFormula(text) ? "'" : "").append(text);
}

std::string csvText(std::string_view text) {
  const std::string cell = csvTextReadBack(text);
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string quoted = "\"";
  for (char c : cell) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::vector<std::vector<std::string>> parseCsv(std::string_view text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, wasQuoted = false;
  auto endCell = [&] {
    row.push_back(cell);
    cell.clear();
    wasQuoted = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') cell += c;
      else if (i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else quoted = false;
    } else if (c == ',') {
      endCell();
    } else if (c == '\n' || (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) {
      if (c == '\r') ++i;
      endCell();
      rows.push_back(std::move(row));
      row.clear();
    } else if (wasQuoted) {
      throw std::invalid_argument("CSV: text after a closing quote at byte " + std::to_string(i));
    } else if (c == '"') {
      if (!cell.empty()) throw std::invalid_argument("CSV: a quote inside an unquoted cell at byte " + std::to_string(i));
      quoted = wasQuoted = true;
    } else {
      cell += c;
    }
  }
  if (quoted) throw std::invalid_argument("CSV: a quoted cell is not closed at the end");
  if (!cell.empty() || wasQuoted || !row.empty()) {
    endCell();
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace drumseg::analysis
