// The rows of photo_summary.csv and <stem>_index.csv: one per image, its name first. The name
// is the user's file name (it may hold commas, quotes, newlines or start like a formula), so
// it is an RFC 4180 text cell (study/analysis/csv.h); the numbers follow as written.
#pragma once

#include <string>
#include <vector>

namespace drumseg::imaging {

extern const char* const kPhotoSummaryHeader;  // the column names, with its newline

// "<image cell>,<numbers[0]>,...\n".
std::string photoSummaryRow(const std::string& image, const std::vector<std::string>& numbers);

}  // namespace drumseg::imaging
