#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "study/analysis/series.h"
#include "study/analysis_steps/step.h"
#include "study/storage/text_file.h"

namespace drumseg::study::analysis_steps {

StepList analysisSteps() {
  StepList steps;
  steps.push_back(makeRunStep());
  steps.push_back(makeMixingStep());
  steps.push_back(makeReposeStep());
  steps.push_back(makeFieldStep());
  steps.push_back(makeProfileStep());
  steps.push_back(makeImpingingStep());  // after the field and the profile it reads
  steps.push_back(makeRadialStep());
  steps.push_back(makePetalsStep());
  steps.push_back(makeFreeFlightStep());  // before the regime, which decides on it
  steps.push_back(makeRegimeStep());
  steps.push_back(makeSteadyStateStep());
  steps.push_back(makeBaselineStep());
  steps.push_back(makeOverlapStep());
  steps.push_back(makeSummaryStep());  // last: reads back what the steps before it read
  return steps;
}

double tailMean(const std::vector<double>& v, std::size_t first) {
  if (first >= v.size()) return kNaN;
  return analysis::seriesStats(v, first).mean;
}

std::string shown(double v) {
  if (!std::isfinite(v)) return "undefined";
  std::ostringstream s;
  s << std::setprecision(4) << v;
  return s.str();
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "";  // undefined: an empty CSV field
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

void writeColumnsCsv(const std::filesystem::path& path, const std::vector<CsvColumn>& columns) {
  std::ostringstream c;
  std::size_t rows = columns.empty() ? 0 : columns[0].values.size();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    c << (k > 0 ? "," : "") << columns[k].name;
    rows = std::min(rows, columns[k].values.size());
  }
  c << '\n';
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t k = 0; k < columns.size(); ++k)
      c << fmt(columns[k].values[r]) << (k + 1 < columns.size() ? ',' : '\n');
  writeTextAtomic(path, c.str());
}

double optionalAttribute(hid_t object, const char* name, double fallback) {
  return h5::hasAttribute(object, name) ? h5::readDoubleAttribute(object, name) : fallback;
}

}  // namespace drumseg::study::analysis_steps
