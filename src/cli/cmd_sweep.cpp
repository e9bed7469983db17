#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "config/sweep.h"
#include "engine/errors.h"
#include "experiment/sweep.h"

namespace scarp::cli {

namespace {

struct SweepCliOptions {
  std::string file, out, task, partition, account, time;
  int jobs = 0, threads = 0, cpus_per_run = 1;
  long index = -1;
  double checkpoint_every_s = -1;
  bool quiet = false, slurm = false, status = false, report = false;
  std::vector<std::string> sbatch_args;
};

}  // namespace

void register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepCliOptions>();
  auto* c = app.add_subcommand(
      "sweep",
      "An ensemble: every member of a sweep file (docs/sweep-file.md) on this machine, or as "
      "Slurm job arrays (--slurm); then the group statistics (summary.json, CSV, HTML)");
  c->add_option("sweep", o->file, "sweep file (TOML)")->required();
  c->add_option("--out", o->out, "sweep folder (overrides the sweep file's out)");
  c->add_option("--jobs", o->jobs, "runs at once (default: the cores / --threads)")
      ->check(CLI::Range(1, 4096));
  c->add_option("--threads", o->threads,
                "threads per run (default: the base experiment's threads, 1 if it says 0)")
      ->check(CLI::Range(1, 4096));
  c->add_flag("--quiet", o->quiet, "no progress display");
  c->add_option("--checkpoint-every", o->checkpoint_every_s,
                "seconds between checkpoints of every run")
      ->check(positive());
  auto* slurm = c->add_flag("--slurm", o->slurm,
                            "submit the members as Slurm job arrays (sbatch) and return");
  c->add_option("--partition", o->partition, "Slurm partition (sbatch --partition)")->needs(slurm);
  c->add_option("--account", o->account, "Slurm account (sbatch --account)")->needs(slurm);
  c->add_option("--time", o->time, "time limit of each Slurm task (sbatch --time)")->needs(slurm);
  c->add_option("--cpus-per-run", o->cpus_per_run,
                "CPUs of each Slurm task, and the threads of its run")
      ->check(CLI::Range(1, 4096))
      ->needs(slurm);
  c->add_option("--sbatch-arg", o->sbatch_args,
                "an extra sbatch option, passed as it is (repeatable: --sbatch-arg=--qos=short)")
      ->allow_extra_args(false)
      ->needs(slurm);
  auto* status = c->add_flag("--status", o->status, "show what is done (the folder, squeue/sacct)");
  auto* report = c->add_flag("--report", o->report, "write the statistics of the finished members");
  slurm->excludes(status)->excludes(report);
  status->excludes(report);
  // internal: what a Slurm array task runs
  auto* task = c->add_option("--task", o->task, "(internal) bed, member or report")
                   ->check(CLI::IsMember({"bed", "member", "report"}))
                   ->group("");
  c->add_option("--index", o->index, "(internal) the task's bed or member index")
      ->check(non_negative())
      ->group("")
      ->needs(task);
  task->excludes(slurm)->excludes(status)->excludes(report);

  c->callback([o] {
    const SweepPlan plan = plan_sweep(load_sweep(o->file, o->out));
    SweepOptions so;
    so.jobs = o->jobs;
    so.threads = o->threads;
    so.quiet = o->quiet;
    so.checkpoint_every_s = o->checkpoint_every_s;
    if (!o->task.empty()) {
      if (o->task != "report" && o->index < 0)
        throw InputError("--task " + o->task + " needs --index");
      if (o->task == "bed") run_sweep_bed_task(plan, static_cast<std::size_t>(o->index), so);
      else if (o->task == "member") run_sweep_member_task(plan, static_cast<std::size_t>(o->index), so);
      else std::printf("summary: %s\n", write_sweep_report(plan, "slurm").c_str());
      return;
    }
    if (o->status) {
      std::fputs(sweep_status(plan).c_str(), stdout);
      return;
    }
    if (o->report) {
      std::printf("summary: %s\n", write_sweep_report(plan, "local").c_str());
      return;
    }
    std::printf("%s: %zu members (%zu groups x %zu seeds), %zu distinct beds, folder %s\n",
                o->file.c_str(), plan.sweep.members.size(), plan.sweep.groups.size(),
                plan.sweep.seeds.size(), plan.beds.size(), plan.sweep.out_dir.c_str());
    std::fflush(stdout);
    if (o->slurm) {
      SlurmOptions sl;
      sl.partition = o->partition;
      sl.account = o->account;
      sl.time = o->time;
      sl.cpus_per_run = o->cpus_per_run;
      sl.sbatch_args = o->sbatch_args;
      std::fputs(submit_sweep_slurm(plan, so, sl).c_str(), stdout);
      return;
    }
    const std::size_t failed = run_sweep_local(plan, so);
    std::printf("summary: %s/sweep/summary.json, report: %s/sweep/report.html\n",
                plan.sweep.out_dir.c_str(), plan.sweep.out_dir.c_str());
    if (failed)
      throw RunError(std::to_string(failed) + " of " + std::to_string(plan.sweep.members.size()) +
                     " members failed (their logs are named above; the others finished)");
  });
}

}  // namespace scarp::cli
