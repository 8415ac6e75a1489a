// index.html for a figure folder: every figure with its caption, and a summary table (our
// numbers beside the paper's). Plain HTML, no scripts; written atomically.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace drumseg::render {

struct FigureEntry {
  std::string file;     // image path relative to the index (e.g. "fig06_steady_states.png")
  std::string caption;  // shown under the image; plain text (HTML-escaped on output)
};

struct SummaryTable {
  std::string caption;                          // e.g. "Our results beside the paper's"
  std::vector<std::string> header;              // column titles, with units
  std::vector<std::vector<std::string>> rows;   // each row as many cells as header
};

// Writes `path` (usually out/<study>/figures/index.html). Throws std::invalid_argument when a
// table row's width differs from the header's; std::runtime_error when writing fails.
void writeFigureIndex(const std::filesystem::path& path, const std::string& title,
                      std::span<const FigureEntry> figures, std::span<const SummaryTable> tables);

// &, <, >, " and ' replaced by entities.
std::string htmlEscape(const std::string& text);

}  // namespace drumseg::render
