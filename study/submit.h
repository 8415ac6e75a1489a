// `drumseg submit STUDY.yaml --slurm`: a study's runs as a Slurm job array (study/slurm.h has
// the scripts and the queue bookkeeping). Plans the study as `drumseg plan` does, submits
// only the runs without run.h5 that are not already queued or running (it asks squeue), the
// beds they still need first and the analyses and figures last, chained with afterok.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "study/plan.h"

namespace drumseg::study {

// The command line after `drumseg submit`; returns the exit code.
int submitCommand(const std::vector<std::string>& args);

// Fills RunState::slurmJob from DIR/slurm/jobs.tsv: the last job of each run, with its state
// from squeue when the queue still holds it ("Slurm job 12_3 RUNNING"), else "Slurm job 12_3,
// no longer queued". Nothing when the study was never submitted or squeue is not installed.
void addSlurmJobs(std::vector<RunState>& states, const std::filesystem::path& outDir);

}  // namespace drumseg::study
