// `drumseg figures STUDY.yaml --out DIR`: the paper's figure set regenerated from a study's runs
// into DIR/figures/ (PNG, named after the paper's figures, and index.html), plus
// DIR/summary.csv (a row per run) and DIR/paper_comparison.md (our numbers beside the paper's,
// the paper's findings judged from ours, and the image-analysis validation).
// Runs that failed or are missing are listed, and every figure whose runs exist is still made.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "study/config.h"

namespace drumseg::study {

struct FigureSetResult {
  std::vector<std::string> written;  // figure files, relative to DIR/figures
  std::vector<std::string> problems; // figures that could not be made, and why
  int runsAnalysed = 0, runsMissing = 0;
};

FigureSetResult makeFigureSet(const StudySpec& study, const std::filesystem::path& outDir,
                              std::ostream& log);

// `drumseg figures STUDY.yaml [--out DIR]`.
int figuresCommand(const std::vector<std::string>& args);

// `drumseg animate RUN.h5 [--out DIR] [--fps N] [--every K]`: a PNG sequence of the front view
// of every K-th frame and, if ffmpeg is on PATH, an MP4.
int animateCommand(const std::vector<std::string>& args);

}  // namespace drumseg::study
