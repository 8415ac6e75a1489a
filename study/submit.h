// `drumseg submit STUDY.yaml --slurm`: a study's runs as a Slurm job array (study/slurm.h has
// the scripts and the queue bookkeeping). Plans the study as `drumseg plan` does, submits
// only the runs without run.h5 that are not already queued or running (it asks squeue), the
// beds they still need first and the analyses and figures last, chained with afterok.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace drumseg::study {

// The command line after `drumseg submit`; returns the exit code.
int submitCommand(const std::vector<std::string>& args);

}  // namespace drumseg::study
