// `drumseg submit STUDY.yaml --slurm`: a study's runs as a Slurm job array (study/orchestration/slurm.h has
// the scripts and the queue bookkeeping). Plans the study as `drumseg plan` does, submits
// only the runs without run.h5 that are not already queued or running (it asks squeue), the
// beds they still need first and the analyses and figures last, chained with afterok.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/orchestration/plan.h"

namespace drumseg::study {

// The command line after `drumseg submit`; returns the exit code.
int submitCommand(const std::vector<std::string>& args);

// Fills RunState::slurmJob from DIR/slurm/jobs.tsv: the last job of each run, with its state
// from squeue while the queue holds it ("Slurm job 12_3 RUNNING"); once it left the queue, the
// final state from sacct, else from the job's log ("Slurm job 12_3 left the queue: TIMEOUT
// (sacct)"). Nothing when the study was never submitted; "(squeue not found)" without squeue.
// When squeue fails (slurmctld down), every state is unknown: reachable is false, and `why`
// holds squeue's own words.
struct SlurmView {
  bool reachable = true;
  std::string why;
};
SlurmView addSlurmJobs(std::vector<RunState>& states, const std::filesystem::path& outDir);

// How many jobs of DIR's ledger (DIR/slurm/jobs.tsv: its beds job, run tasks and figures job)
// the queue still holds, pending or running: 0 without a ledger (never submitted); nullopt when
// squeue is missing or fails.
std::optional<int> queuedSlurmJobs(const std::filesystem::path& outDir);

}  // namespace drumseg::study
