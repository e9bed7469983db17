// Ensembles: `scarp sweep` (docs/sweep-file.md).  A sweep file (config/sweep.h) expands into
// members, each a whole study (`scarp run`) in its own folder, run as child processes of the
// scarp binary on this machine or as Slurm job arrays, then aggregated into group statistics.
//
// The sweep folder <out>/ is the only shared state:
//   sweep/        plan.csv (member, group, seed, values, bed), summary.json, summary.csv,
//                 members.csv, report.html, figures/, jobs.json (Slurm), slurm/ (scripts, logs),
//                 lock (held by a running local sweep)
//   beds/<fp>/    one bed per distinct stage_fingerprint(Consolidate): generate/ and
//                 consolidate/ made once by `scarp generate` and `scarp consolidate`, bed.log
//   members/<name>/  a `scarp run` folder: member.toml, member.log, sweep.done or sweep.failed
//
// Stage sharing, safe under concurrency: a bed folder is written only by its bed task; a member
// task starts only once its bed is finished (locally by the scheduler, on Slurm by
// --dependency=afterok), copies the bed's finished generate/ and consolidate/ into its own
// folder (into a temporary name, then renamed, so a half copy is never taken for a finished
// stage), and `scarp run` then reuses them (study.cpp's stage reuse) and runs only the fault
// stages.  Nothing else is written by two tasks.  Resume: a member with sweep.done is skipped;
// a bed whose stages are finished is not rerun; an interrupted bed or member continues from its
// checkpoints (the stages' own resume).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "config/sweep.h"

namespace scarp {

class Progress;

struct SweepBed {
  std::string fingerprint;           // stage_fingerprint(..., Stage::Consolidate)
  std::string dir;                   // <out>/beds/<fingerprint>
  ExperimentConfig config;           // the first member's, with the fault table at its defaults
  std::vector<std::size_t> members;  // members faulting this bed
};

struct SweepPlan {
  SweepConfig sweep;
  std::vector<SweepBed> beds;
  std::vector<std::size_t> bed_of;  // per member
};

SweepPlan plan_sweep(SweepConfig sweep);

struct SweepOptions {
  int jobs = 0;          // runs at once; 0 = the cores / threads per run (at least 1)
  int threads = 0;       // threads per run; 0 = the base experiment's `threads` if > 0, else 1
  bool quiet = false;    // no progress display
  double checkpoint_every_s = -1;  // passed to every run when >= 0
  std::string scarp;     // the scarp binary; empty = /proc/self/exe
};

struct SlurmOptions {
  std::string partition, account, time;
  int cpus_per_run = 1;
  std::vector<std::string> sbatch_args;  // passed to every sbatch as they are
};

// Member and bed states, read from the folders.
bool sweep_member_done(const SweepPlan& p, std::size_t member);
bool sweep_member_failed(const SweepPlan& p, std::size_t member);
bool sweep_bed_done(const SweepPlan& p, std::size_t bed);

// Runs every unfinished member on this machine (a pool of child processes), then writes the
// report.  Returns the number of failed members (each reported with its log's last lines).
std::size_t run_sweep_local(const SweepPlan& p, const SweepOptions& o);

// Submits the unfinished beds and members as Slurm job arrays and the report as a last job;
// records the ids in <out>/sweep/jobs.json.  Returns a description of what was submitted.
std::string submit_sweep_slurm(const SweepPlan& p, const SweepOptions& o, const SlurmOptions& s);

// One task, as a Slurm array task runs it (and the local scheduler's steps): the bed's stages,
// or a member's run.  Throws RunError when it failed.
void run_sweep_bed_task(const SweepPlan& p, std::size_t bed, const SweepOptions& o);
void run_sweep_member_task(const SweepPlan& p, std::size_t member, const SweepOptions& o);

// What is done, running and failed (the folder, and squeue/sacct for Slurm jobs).
std::string sweep_status(const SweepPlan& p);

// Aggregation: <out>/sweep/summary.json, summary.csv, members.csv, report.html, figures.
// `scheduler` is "local" or "slurm".  Returns the path of summary.json.
std::string write_sweep_report(const SweepPlan& p, const std::string& scheduler);

}  // namespace scarp
