#include "experiment/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "analysis/statistics.h"
#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "experiment/analyze.h"
#include "experiment/consolidate.h"
#include "experiment/fault.h"
#include "experiment/layout.h"
#include "experiment/study.h"
#include "io/atomic_file.h"
#include "io/json_reader.h"
#include "io/output_dir.h"
#include "io/process.h"
#include "io/progress.h"
#include "output/json.h"
#include "output/plot.h"
#include "output/report.h"

namespace scarp {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kLogTail = 8;  // lines of a failed run's log shown

std::string sweep_dir(const SweepPlan& p) { return p.sweep.out_dir + "/sweep"; }
std::string member_dir(const SweepPlan& p, std::size_t m) {
  return p.sweep.members[m].config.output.dir;
}
std::string member_log(const SweepPlan& p, std::size_t m) { return member_dir(p, m) + "/member.log"; }
std::string bed_log(const SweepPlan& p, std::size_t b) { return p.beds[b].dir + "/bed.log"; }

std::string self_exe(const SweepOptions& o) {
  if (!o.scarp.empty()) return o.scarp;
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find the scarp binary (/proc/self/exe): " + ec.message());
  return p.string();
}

int threads_per_run(const SweepPlan& p, const SweepOptions& o) {
  if (o.threads > 0) return o.threads;
  return p.sweep.base.threads > 0 ? p.sweep.base.threads : 1;
}

std::vector<std::string> common_args(const SweepPlan& p, const SweepOptions& o) {
  std::vector<std::string> a = {"--quiet", "--threads", std::to_string(threads_per_run(p, o))};
  if (o.checkpoint_every_s >= 0) {
    a.push_back("--checkpoint-every");
    a.push_back(json_number(o.checkpoint_every_s));
  }
  return a;
}

// Prepares a run folder for `config` (the folder guard: another experiment's folder is refused)
// and writes the experiment file the child reads.
std::string prepare_run_folder(const ExperimentConfig& config, const std::string& file_name) {
  const std::string toml = dump_experiment(config);
  prepare_output_dir(config.output.dir, toml, fingerprint(config), false);
  const std::string path = config.output.dir + "/" + file_name;
  write_file_atomic(path, toml);
  return path;
}

// Copies a finished stage folder of the bed into the member folder: into a temporary name,
// then renamed, so that a partial copy is never taken for a finished stage.
void copy_stage(const std::string& from, const std::string& to) {
  if (fs::exists(to)) return;
  const std::string tmp = to + ".copying";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::copy(from, tmp, fs::copy_options::recursive, ec);
  if (ec) throw RunError("cannot copy " + from + " to " + tmp + ": " + ec.message());
  fs::rename(tmp, to, ec);
  if (ec) throw RunError("cannot rename " + tmp + " to " + to + ": " + ec.message());
}

// The member's folder made ready for `scarp run` (folder, experiment file, the bed's stages);
// returns the command.
std::vector<std::string> member_command(const SweepPlan& p, std::size_t m, const SweepOptions& o) {
  const SweepBed& bed = p.beds[p.bed_of[m]];
  if (!sweep_bed_done(p, p.bed_of[m]))
    throw RunError("the bed " + bed.dir + " is not finished (see " + bed.dir + "/bed.log)");
  const ExperimentConfig& c = p.sweep.members[m].config;
  const std::string toml = prepare_run_folder(c, "member.toml");
  for (const char* stage : {layout::kGenerate, layout::kConsolidate})
    copy_stage(layout::stage_dir(bed.dir, stage), layout::stage_dir(c.output.dir, stage));
  std::error_code ec;
  fs::remove(c.output.dir + "/sweep.failed", ec);
  std::vector<std::string> cmd = {self_exe(o), "run", toml, "--out", c.output.dir};
  for (const std::string& a : common_args(p, o)) cmd.push_back(a);
  return cmd;
}

// The bed's remaining commands (generate, consolidate), each to run after the previous.
std::vector<std::vector<std::string>> bed_commands(const SweepPlan& p, std::size_t b,
                                                   const SweepOptions& o) {
  const SweepBed& bed = p.beds[b];
  const std::string toml = prepare_run_folder(bed.config, "bed.toml");
  std::vector<std::vector<std::string>> cmds;
  for (const char* stage : {layout::kGenerate, layout::kConsolidate}) {
    const std::string d = layout::stage_dir(bed.dir, stage);
    const bool done = std::string_view(stage) == layout::kGenerate
                          ? finished_generate(d, stage_fingerprint(bed.config, Stage::Generate)).has_value()
                          : finished_consolidate(d, stage_fingerprint(bed.config, Stage::Consolidate)).has_value();
    if (done) continue;
    std::vector<std::string> cmd = {self_exe(o), stage, toml, "--out", bed.dir};
    for (const std::string& a : common_args(p, o)) cmd.push_back(a);
    cmds.push_back(std::move(cmd));
  }
  return cmds;
}

void mark_member(const SweepPlan& p, std::size_t m, int status) {
  const std::string d = member_dir(p, m);
  std::error_code ec;
  if (status == 0) {
    fs::remove(d + "/sweep.failed", ec);
    write_file_atomic(d + "/sweep.done", "ok\n");
  } else {
    write_file_atomic(d + "/sweep.failed", "exit " + std::to_string(status) + "\n");
  }
}

std::string indent(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) { out += "    | "; out += l + "\n"; }
  return out;
}

std::string failure_report(const std::string& what, int status, const std::string& log) {
  return "sweep: " + what + " failed (exit " + std::to_string(status) + "); log " + log +
         ", last lines:\n" + indent(last_lines(log, kLogTail));
}

// ----- a lock on the sweep folder, held while a local sweep runs -----
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    fs::create_directories(dir);
    path_ = dir + "/lock";
    fd_ = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw RunError("cannot open " + path_);
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw InputError(dir + ": another scarp sweep is running in this folder (" + path_ +
                       " is locked); wait for it, or use another --out");
    }
    const std::string pid = std::to_string(getpid()) + "\n";
    (void)!ftruncate(fd_, 0);
    (void)!write(fd_, pid.data(), pid.size());
  }
  ~FolderLock() {
    if (fd_ >= 0) close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  static bool held(const std::string& dir) {
    const std::string path = dir + "/lock";
    const int fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return false;
    const bool locked = flock(fd, LOCK_EX | LOCK_NB) != 0;
    close(fd);
    return locked;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_plan(const SweepPlan& p) {
  std::string csv = "member,name,group,seed";
  for (const SweepAxis& a : p.sweep.axes) { csv += ","; csv += csv_field(a.key); }
  csv += ",bed\n";
  for (const SweepMember& m : p.sweep.members) {
    csv += std::to_string(m.index) + "," + csv_field(m.name) + "," + std::to_string(m.group) +
           "," + std::to_string(m.seed);
    for (const std::string& v : m.values) { csv += ","; csv += csv_field(v); }
    csv += ",";
    csv += p.beds[p.bed_of[m.index]].fingerprint + "\n";
  }
  fs::create_directories(sweep_dir(p));
  write_file_atomic(sweep_dir(p) + "/plan.csv", csv);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// plan and states

SweepPlan plan_sweep(SweepConfig sweep) {
  SweepPlan p;
  p.sweep = std::move(sweep);
  std::map<std::string, std::size_t> by_fp;
  for (const SweepMember& m : p.sweep.members) {
    const std::string fp = stage_fingerprint(m.config, Stage::Consolidate);
    auto it = by_fp.find(fp);
    if (it == by_fp.end()) {
      SweepBed b;
      b.fingerprint = fp;
      b.dir = p.sweep.out_dir + "/beds/" + fp;
      b.config = m.config;
      b.config.fault = FaultConfig{};  // the bed's own fingerprint does not change with the faults
      b.config.calibration.enabled = false;
      b.config.name = p.sweep.base.name + " bed " + fp;
      b.config.output.dir = b.dir;
      it = by_fp.emplace(fp, p.beds.size()).first;
      p.beds.push_back(std::move(b));
    }
    p.beds[it->second].members.push_back(m.index);
    p.bed_of.push_back(it->second);
  }
  return p;
}

bool sweep_member_done(const SweepPlan& p, std::size_t m) {
  return fs::exists(member_dir(p, m) + "/sweep.done");
}
bool sweep_member_failed(const SweepPlan& p, std::size_t m) {
  return fs::exists(member_dir(p, m) + "/sweep.failed");
}
bool sweep_bed_done(const SweepPlan& p, std::size_t b) {
  const SweepBed& bed = p.beds[b];
  return finished_generate(layout::stage_dir(bed.dir, layout::kGenerate),
                           stage_fingerprint(bed.config, Stage::Generate)) &&
         finished_consolidate(layout::stage_dir(bed.dir, layout::kConsolidate),
                              stage_fingerprint(bed.config, Stage::Consolidate));
}

// ---------------------------------------------------------------------------------------------
// tasks (a Slurm array task; the local scheduler runs the same steps)

void run_sweep_bed_task(const SweepPlan& p, std::size_t b, const SweepOptions& o) {
  if (b >= p.beds.size())
    throw InputError("bed index " + std::to_string(b) + " is out of range: the sweep has " +
                     std::to_string(p.beds.size()) + " beds");
  for (const auto& cmd : bed_commands(p, b, o)) {
    const int st = wait_for(spawn_logged(cmd, bed_log(p, b)));
    if (st != 0)
      throw RunError(failure_report("bed " + p.beds[b].dir, st, bed_log(p, b)));
  }
}

void run_sweep_member_task(const SweepPlan& p, std::size_t m, const SweepOptions& o) {
  if (m >= p.sweep.members.size())
    throw InputError("member index " + std::to_string(m) + " is out of range: the sweep has " +
                     std::to_string(p.sweep.members.size()) + " members");
  if (sweep_member_done(p, m)) return;
  const std::vector<std::string> cmd = member_command(p, m, o);
  const int st = wait_for(spawn_logged(cmd, member_log(p, m)));
  mark_member(p, m, st);
  if (st != 0)
    throw RunError(failure_report("member " + p.sweep.members[m].name, st, member_log(p, m)));
}

// ---------------------------------------------------------------------------------------------
// the local pool

namespace {

// The local scheduler's state: which beds and members wait, run, are done or failed, the
// processes running, and the progress line.  Beds start first (they unblock members); a
// member starts once its bed is done; at most `jobs` processes at once.
class LocalSweep {
 public:
  enum State { waiting, running, done, failed };

  LocalSweep(const SweepPlan& p, const SweepOptions& o, std::size_t jobs)
      : p_(p), o_(o), jobs_(jobs), members_(p.sweep.members.size(), waiting),
        beds_(p.beds.size(), waiting), bed_left_(p.beds.size()), progress_(progress_options(o)) {
    std::size_t skipped = 0;
    for (std::size_t m = 0; m < members_.size(); ++m)
      if (sweep_member_done(p_, m)) {
        members_[m] = done;
        ++skipped;
      } else {
        ++work_total_;
      }
    for (std::size_t b = 0; b < beds_.size(); ++b) {
      bool needed = false;
      for (std::size_t m : p_.beds[b].members) needed = needed || members_[m] == waiting;
      if (!needed || sweep_bed_done(p_, b))
        beds_[b] = done;
      else
        ++work_total_;
    }
    progress_.begin("sweep", 0, 0);
    if (skipped)
      note("sweep: " + std::to_string(skipped) + " of " + std::to_string(members_.size()) +
           " members finished before (skipped)");
  }

  // Starts what is ready, beds first; false when nothing runs any more.
  bool start_ready() {
    for (std::size_t b = 0; b < beds_.size() && running_.size() < jobs_; ++b)
      if (beds_[b] == waiting) start_bed(b);
    for (std::size_t m = 0; m < members_.size() && running_.size() < jobs_; ++m)
      if (members_[m] == waiting && beds_[p_.bed_of[m]] == done) start_member(m);
    show();
    return !running_.empty();
  }

  // A finished process (false when it is not one of ours).
  bool finished(pid_t pid, int status) {
    const auto it = running_.find(pid);
    if (it == running_.end()) return false;
    const Job j = it->second;
    running_.erase(it);
    if (j.bed)
      bed_finished(j.index, status);
    else
      member_finished(j.index, status);
    return true;
  }

  void stop_all() const {
    for (const auto& [pid, j] : running_) kill(pid, SIGTERM);
    for (const auto& [pid, j] : running_) wait_for(pid);
  }

  std::size_t end() {
    progress_.end(std::to_string(members_.size() - failed_) + "/" +
                  std::to_string(members_.size()) + " members finished");
    return failed_;
  }

 private:
  struct Job {
    bool bed;
    std::size_t index;
  };

  static Progress::Options progress_options(const SweepOptions& o) {
    Progress::Options po;
    po.mode = o.quiet ? Progress::Mode::quiet : Progress::Mode::automatic;
    return po;
  }

  // failures are reported even when quiet; the rest only with the progress display
  void note(const std::string& s) {
    if (progress_.mode() == Progress::Mode::quiet && s.find(" failed") != std::string::npos)
      std::fputs((s + (s.back() == '\n' ? "" : "\n")).c_str(), stderr);
    else
      progress_.note(s);
  }

  void fail_member(std::size_t m, const std::string& why) {
    members_[m] = failed;
    ++failed_;
    ++work_done_;
    note(why);
  }

  void start_bed(std::size_t b) {
    try {
      bed_left_[b] = bed_commands(p_, b, o_);
    } catch (const std::exception& e) {
      beds_[b] = failed;
      ++work_done_;
      for (std::size_t m : p_.beds[b].members)
        if (members_[m] == waiting) fail_member(m, "sweep: member " + p_.sweep.members[m].name + ": " + e.what());
      return;
    }
    if (bed_left_[b].empty()) {
      beds_[b] = done;
      ++work_done_;
      return;
    }
    beds_[b] = running;
    next_bed_step(b);
  }

  void next_bed_step(std::size_t b) {
    const auto cmd = bed_left_[b].front();
    bed_left_[b].erase(bed_left_[b].begin());
    running_[spawn_logged(cmd, bed_log(p_, b))] = {true, b};
  }

  void start_member(std::size_t m) {
    try {
      const auto cmd = member_command(p_, m, o_);
      running_[spawn_logged(cmd, member_log(p_, m))] = {false, m};
      members_[m] = running;
    } catch (const std::exception& e) {
      mark_member(p_, m, 1);
      fail_member(m, "sweep: member " + p_.sweep.members[m].name + " could not start: " + e.what());
    }
  }

  void bed_finished(std::size_t b, int status) {
    if (status == 0 && !bed_left_[b].empty()) {
      next_bed_step(b);
      return;
    }
    ++work_done_;
    if (status == 0) {
      beds_[b] = done;
      return;
    }
    beds_[b] = failed;
    note(failure_report("bed " + p_.beds[b].dir, status, bed_log(p_, b)));
    for (std::size_t m : p_.beds[b].members)
      if (members_[m] == waiting) {
        fs::create_directories(member_dir(p_, m));
        write_file_atomic(member_dir(p_, m) + "/sweep.failed", "its bed failed: " + bed_log(p_, b) + "\n");
        fail_member(m, "sweep: member " + p_.sweep.members[m].name +
                           " failed: not run, its bed failed (" + bed_log(p_, b) + ")");
      }
  }

  void member_finished(std::size_t m, int status) {
    mark_member(p_, m, status);
    ++work_done_;
    if (status == 0) {
      members_[m] = done;
      return;
    }
    members_[m] = failed;
    ++failed_;
    note(failure_report("member " + p_.sweep.members[m].name, status, member_log(p_, m)));
  }

  void show() {
    std::size_t mdone = 0, nrun = 0, bdone = 0;
    for (State s : members_) mdone += s == done, nrun += s == running;
    for (State s : beds_) bdone += s == done, nrun += s == running;
    const std::string d = "members " + std::to_string(mdone) + "/" + std::to_string(members_.size()) +
                          " done, " + std::to_string(nrun) + " running, " + std::to_string(failed_) +
                          " failed; beds " + std::to_string(bdone) + "/" + std::to_string(beds_.size());
    progress_.update(static_cast<long>(work_done_),
                     work_total_ ? static_cast<double>(work_done_) / static_cast<double>(work_total_) : 1.0,
                     d);
  }

  const SweepPlan& p_;
  const SweepOptions& o_;
  std::size_t jobs_;
  std::vector<State> members_, beds_;
  std::vector<std::vector<std::vector<std::string>>> bed_left_;  // a bed's remaining commands
  std::map<pid_t, Job> running_;
  std::size_t work_total_ = 0, work_done_ = 0, failed_ = 0;
  Progress progress_;
};

}  // namespace

std::size_t run_sweep_local(const SweepPlan& p, const SweepOptions& o) {
  const std::string sdir = sweep_dir(p);
  FolderLock lock(sdir);
  write_plan(p);
  const int tpr = threads_per_run(p, o);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : std::max<std::size_t>(1, cores / static_cast<unsigned>(tpr));
  LocalSweep sweep(p, o, jobs);

  struct sigaction sa {}, old_int{}, old_term{};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  g_stop = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  while (!g_stop && sweep.start_ready()) {
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    sweep.finished(pid, exit_status(st));
  }
  if (g_stop) sweep.stop_all();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (g_stop)
    throw RunError("sweep interrupted; run the same command again to resume (finished members "
                   "are kept, interrupted ones resume from their checkpoints)");
  const std::size_t failed = sweep.end();
  write_sweep_report(p, "local");
  return failed;
}

// ---------------------------------------------------------------------------------------------
// Slurm

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string index_list(const std::vector<std::size_t>& v) {
  std::string s;
  for (std::size_t i : v) { if (!s.empty()) s += ','; s += std::to_string(i); }
  return s;
}

std::string submit(const std::vector<std::string>& argv) {
  const Captured c = run_captured(argv);
  if (c.status != 0) {
    std::string cmd;
    for (const std::string& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    std::string err = c.err.empty() ? c.out : c.err;
    for (char& ch : err)
      if (ch == '\n') ch = ' ';
    throw RunError("sbatch failed (exit " + std::to_string(c.status) + "): " + err + " [" + cmd + "]");
  }
  std::string id = c.out.substr(0, c.out.find_first_of(";\n"));  // --parsable: id[;cluster]
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw RunError("sbatch --parsable printed no job id: '" + c.out + "'");
  return id;
}

}  // namespace

std::string submit_sweep_slurm(const SweepPlan& p, const SweepOptions& o, const SlurmOptions& s) {
  const std::string sdir = sweep_dir(p);
  fs::create_directories(sdir + "/slurm");
  if (FolderLock::held(sdir))
    throw InputError(sdir + ": a local scarp sweep is running in this folder; wait for it");
  if (!program_available("sbatch"))
    throw InputError("sbatch is not in PATH: --slurm needs the Slurm client commands");
  write_plan(p);
  const std::string exe = self_exe(o);
  const std::string sweep_abs = fs::absolute(p.sweep.path).lexically_normal().string();
  SweepOptions task = o;
  task.threads = s.cpus_per_run;
  const auto script = [&](const std::string& name, const std::string& args) {
    std::string cmd = shell_quote(exe) + " sweep " + shell_quote(sweep_abs) + " --out " +
                      shell_quote(p.sweep.out_dir) + " " + args;
    for (const std::string& a : common_args(p, task)) { cmd += " "; cmd += shell_quote(a); }
    const std::string path = sdir + "/slurm/" + name + ".sh";
    write_file_atomic(path, "#!/bin/sh\n# written by scarp sweep --slurm for " + sweep_abs +
                                "\nexec " + cmd + "\n");
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    return path;
  };
  const auto sbatch = [&](const std::string& name, const std::string& array,
                          const std::string& dependency, const std::string& script_path,
                          const std::string& log) {
    std::vector<std::string> a = {"sbatch", "--parsable", "--job-name=scarp-" + name,
                                  "--output=" + sdir + "/slurm/" + log,
                                  "--cpus-per-task=" + std::to_string(s.cpus_per_run)};
    if (!array.empty()) a.push_back("--array=" + array);
    if (!dependency.empty()) a.push_back("--dependency=" + dependency);
    if (!s.partition.empty()) a.push_back("--partition=" + s.partition);
    if (!s.account.empty()) a.push_back("--account=" + s.account);
    if (!s.time.empty()) a.push_back("--time=" + s.time);
    for (const std::string& x : s.sbatch_args) a.push_back(x);
    a.push_back(script_path);
    return submit(a);
  };

  std::vector<std::size_t> members, beds;
  for (std::size_t m = 0; m < p.sweep.members.size(); ++m)
    if (!sweep_member_done(p, m)) members.push_back(m);
  for (std::size_t b = 0; b < p.beds.size(); ++b) {
    bool needed = false;
    for (std::size_t m : p.beds[b].members) needed = needed || !sweep_member_done(p, m);
    if (needed && !sweep_bed_done(p, b)) beds.push_back(b);
  }
  Json jobs = Json::object();
  const auto record = [&] { write_json(sdir + "/jobs.json", jobs); };
  std::string said;
  std::string bed_job, member_job;
  if (!beds.empty()) {
    bed_job = sbatch("beds", index_list(beds), "",
                     script("bed", "--task bed --index \"$SLURM_ARRAY_TASK_ID\""), "bed-%a.out");
    jobs.set("beds", bed_job);
    jobs.set("bed_tasks", Json::array(std::vector<long>(beds.begin(), beds.end())));
    record();
    said += "beds: job ";
    said += bed_job + " (" + std::to_string(beds.size()) + " tasks)\n";
  }
  if (!members.empty()) {
    member_job = sbatch("members", index_list(members), bed_job.empty() ? "" : "afterok:" + bed_job,
                        script("member", "--task member --index \"$SLURM_ARRAY_TASK_ID\""),
                        "member-%a.out");
    jobs.set("members", member_job);
    jobs.set("member_tasks", Json::array(std::vector<long>(members.begin(), members.end())));
    record();
    said += "members: job " + member_job + " (" + std::to_string(members.size()) + " tasks" +
            (bed_job.empty() ? "" : ", after the beds") + ")\n";
  }
  const std::string report_job =
      sbatch("report", "", member_job.empty() ? "" : "afterany:" + member_job,
             script("report", "--task report"), "report.out");
  jobs.set("report", report_job);
  record();
  said += "report: job ";
  said += report_job + (member_job.empty() ? "" : " (after the members)") + "\n";
  said += "job ids: " + sdir + "/jobs.json; progress: scarp sweep " + p.sweep.path +
          " --status\n";
  return said;
}

// ---------------------------------------------------------------------------------------------
// status

std::string sweep_status(const SweepPlan& p) {
  const std::size_t M = p.sweep.members.size();
  std::size_t done = 0, failed = 0, started = 0;
  std::vector<std::string> failed_names;
  for (std::size_t m = 0; m < M; ++m) {
    if (sweep_member_done(p, m)) {
      ++done;
    } else if (sweep_member_failed(p, m)) {
      ++failed;
      failed_names.push_back(p.sweep.members[m].name + " (" + member_log(p, m) + ")");
    } else if (fs::exists(member_log(p, m))) {
      ++started;
    }
  }
  std::size_t beds_done = 0;
  for (std::size_t b = 0; b < p.beds.size(); ++b) beds_done += sweep_bed_done(p, b) ? 1 : 0;
  std::ostringstream o;
  o << p.sweep.path << ": " << M << " members in " << p.sweep.groups.size() << " groups, "
    << p.beds.size() << " distinct beds; folder " << p.sweep.out_dir << "\n";
  o << "beds finished: " << beds_done << "/" << p.beds.size() << "\n";
  o << "members finished: " << done << "/" << M << ", failed: " << failed
    << ", started but not finished: " << started << ", not started: " << (M - done - failed - started)
    << "\n";
  for (const std::string& f : failed_names) o << "  failed: " << f << "\n";
  if (FolderLock::held(sweep_dir(p))) o << "a local scarp sweep is running in this folder\n";
  const std::string jobs_path = sweep_dir(p) + "/jobs.json";
  if (fs::exists(jobs_path)) {
    const JsonValue j = read_json(jobs_path);
    std::vector<std::pair<std::string, std::string>> ids;
    for (const char* k : {"beds", "members", "report"})
      if (const JsonValue* v = j.get(k); v && v->type() == JsonValue::Type::String)
        ids.emplace_back(k, v->string());
    std::string list;
    for (const auto& [k, id] : ids) list += (list.empty() ? "" : ",") + id;
    o << "Slurm jobs:";
    for (const auto& [k, id] : ids) o << " " << k << " " << id;
    o << "\n";
    if (!list.empty() && program_available("squeue")) {
      const Captured q = run_captured({"squeue", "-h", "-j", list, "-o", "%i %T %R"});
      o << "squeue: " << (q.out.empty() ? "no job of this sweep is queued or running\n" : "\n" + q.out);
    }
    if (!list.empty() && program_available("sacct")) {
      const Captured a = run_captured({"sacct", "-n", "-X", "-P", "-j", list, "-o", "JobID,State,ExitCode"});
      if (a.status == 0 && !a.out.empty()) o << "sacct (JobID|State|ExitCode):\n" << a.out;
    }
  }
  if (fs::exists(sweep_dir(p) + "/summary.json"))
    o << "report: " << sweep_dir(p) << "/report.html\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// aggregation

namespace {

// Where a metric is read: each fault run's analysis, each fault run's own summary, or the
// bed's consolidation summary.
enum class From { analysis, fault, bed };
struct MetricDef {
  const char* family;
  const char* path;  // in the summary.json
  const char* unit;  // "" dimensionless
  const char* label;
  From from;
  bool per_g() const { return from != From::bed; }
};
constexpr MetricDef kMetrics[] = {
    {"band_width", "distortion_zone.mean_band_width_mm", "mm", "mean shear-band width", From::analysis},
    {"hinge_width", "distortion_zone.mean_width_mm", "mm", "hinge-to-hinge width", From::analysis},
    {"band_thickness", "band_from_strain.mean_band_thickness_mm", "mm",
     "band thickness from the strain field", From::analysis},
    {"slip_thickness", "band_from_slip.mean_band_thickness_mm", "mm",
     "slip zone thickness, 10-90 % (no smoothing)", From::analysis},
    {"slip_core_thickness", "band_from_slip.mean_core_thickness_mm", "mm",
     "slip zone core thickness, 25-75 % (no smoothing)", From::analysis},
    {"band_strain_width", "band_from_strain.mean_horizontal_width_mm", "mm",
     "horizontal band width from the strain field", From::analysis},
    {"zone_start_x", "surface.zone_start_x_mm", "mm", "deformation begins at x", From::analysis},
    {"scarp_x", "surface.scarp_x_mm", "mm", "scarp position x", From::analysis},
    {"max_slope", "surface.max_slope_deg", "deg", "maximum surface slope", From::analysis},
    {"near_surface_dip", "distortion_zone.near_surface_dip_deg", "deg", "near-surface rupture dip", From::analysis},
    {"outcrop_throw", "rupture_outcrop.throw_mm", "mm", "throw at which the rupture outcrops", From::analysis},
    {"kappa", "kappa_mid_depth", "", "dimensionless stiffness at mid-depth", From::fault},
    {"settlement_last", "settlement_last_mm", "mm", "settlement at the last g-level", From::bed},
    {"K0_last", "K0_last", "", "K0 at the last g-level", From::bed},
};

struct Metric {
  std::string name;  // e.g. band_width_80g_mm, settlement_last_mm, K0_last
  const MetricDef* def;
  double g = 0;      // per_g metrics
  std::string file;  // relative to the member folder
};

std::string metric_name(const MetricDef& d, double g) {
  std::string n = d.family;
  if (d.per_g()) { n += "_"; n += g_label(g) + "g"; }
  if (*d.unit) n += std::string("_") + d.unit;
  return n;
}

std::vector<Metric> metrics_of(const SweepPlan& p) {
  std::set<double> gs;
  for (const SweepMember& m : p.sweep.members)
    for (double g : m.config.fault.g_levels) gs.insert(g);
  std::vector<Metric> out;
  for (const MetricDef& d : kMetrics) {
    if (!d.per_g()) {
      out.push_back({metric_name(d, 0), &d, 0, std::string(layout::kConsolidate) + "/summary.json"});
      continue;
    }
    for (double g : gs)
      out.push_back({metric_name(d, g), &d, g,
                     fault_dir_name(g) + (d.from == From::analysis ? std::string("/") + layout::kRunAnalysis : std::string()) +
                         "/summary.json"});
  }
  return out;
}

// The value of a metric in a finished member: nullopt when the summary has no number for it.
std::optional<double> member_value(const std::string& dir, const Metric& mt,
                                   std::map<std::string, JsonValue>& cache) {
  const std::string path = dir + "/" + mt.file;
  auto it = cache.find(path);
  if (it == cache.end()) {
    if (!fs::exists(path)) return std::nullopt;
    it = cache.emplace(path, read_json(path)).first;
  }
  const JsonValue* v = it->second.find(mt.def->path);
  if (!v || !v->is_number()) return std::nullopt;
  return v->number();
}

// A varied value's TOML text as JSON (numbers, strings, booleans and arrays read the same).
Json value_json(const std::string& toml_text) {
  try {
    const JsonValue v = parse_json(toml_text, "value");
    const std::function<Json(const JsonValue&)> conv = [&](const JsonValue& x) -> Json {
      switch (x.type()) {
        case JsonValue::Type::Number: return x.number();
        case JsonValue::Type::String: return x.string();
        case JsonValue::Type::Bool: return x.boolean();
        case JsonValue::Type::Array: {
          Json a = Json::array();
          for (const JsonValue& e : x.items()) a.push(conv(e));
          return a;
        }
        default: return Json();
      }
    };
    return conv(v);
  } catch (const InputError&) {
    return toml_text;
  }
}

std::optional<double> numeric(const std::string& text) {
  try {
    const JsonValue v = parse_json(text, "value");
    if (v.is_number()) return v.number();
  } catch (const InputError&) {
  }
  return std::nullopt;
}

std::string unit_label(const MetricDef& d) {
  return std::string(d.label) + (*d.unit ? std::string(" (") + (std::string(d.unit) == "deg" ? "°" : d.unit) + ")" : "");
}

struct GroupStats {
  std::vector<std::size_t> done;  // members with results
  std::map<std::string, analysis::SampleStats> stats;
  std::map<std::string, std::size_t> missing;
  std::map<std::string, std::vector<double>> by_member;  // per done member, NaN when missing
};

// The paper's trends between g-levels (MODEL.md section 9), each judged on a metric family from
// the seeds' paired differences: a seed's bed faulted at two g-levels is one pair, so the
// bed-to-bed scatter that both runs share cancels.
struct TrendDef {
  const char* key;
  const char* statement;
  const char* family;
  bool at_lowest;  // the extreme is at the lowest g-level (else at the highest)
  int sign;        // +1: the extreme is the largest value, -1: the smallest
};
constexpr TrendDef kTrends[] = {
    {"widest_band_at_lowest_g", "the shear band is widest at the lowest g-level", "band_width", true, +1},
    {"widest_band_at_lowest_g", "the shear band is widest at the lowest g-level", "band_thickness", true, +1},
    {"widest_band_at_lowest_g", "the shear band is widest at the lowest g-level", "slip_thickness", true, +1},
    {"narrowest_band_at_highest_g", "the shear band is narrowest at the highest g-level", "band_width", false, -1},
    {"narrowest_band_at_highest_g", "the shear band is narrowest at the highest g-level", "band_thickness", false, -1},
    {"narrowest_band_at_highest_g", "the shear band is narrowest at the highest g-level", "slip_thickness", false, -1},
    {"steepest_slope_at_lowest_g", "the surface slope is steepest at the lowest g-level", "max_slope", true, +1},
};

struct TrendResult {
  const TrendDef* def;
  const MetricDef* metric;
  analysis::Trend trend;
};

// The trends of one group over the g-levels its metrics have.
std::vector<TrendResult> group_trends(const std::vector<Metric>& metrics, const GroupStats& gs) {
  std::vector<TrendResult> out;
  for (const TrendDef& t : kTrends) {
    std::vector<const Metric*> runs;  // this family's metrics, by g-level
    for (const Metric& mt : metrics)
      if (mt.def->family == std::string_view(t.family) && gs.by_member.count(mt.name)) runs.push_back(&mt);
    if (runs.size() < 2) continue;
    std::sort(runs.begin(), runs.end(), [](const Metric* a, const Metric* b) { return a->g < b->g; });
    std::vector<double> g;
    std::vector<std::vector<double>> by_g;
    for (const Metric* m : runs) {
      g.push_back(m->g);
      by_g.push_back(gs.by_member.at(m->name));
    }
    out.push_back({&t, runs.front()->def, analysis::extreme_trend(g, by_g, t.at_lowest, t.sign)});
  }
  return out;
}

// Error-bar figure: one series per (g-level, other-axes combination) of `family` against
// axis `a` (or against the g-level when a == npos).
void errorbar_figure(const SweepPlan& p, const std::vector<Metric>& metrics,
                     const std::vector<GroupStats>& gs, const MetricDef& d, std::size_t a,
                     const std::string& stem) {
  plot::Figure fig;
  auto& ax = fig.axes();
  const std::string xl = a == std::string::npos ? "g-level (g)" : p.sweep.axes[a].key;
  ax.title(unit_label(d) + (a == std::string::npos ? " by g-level" : " against " + xl) +
           " (mean and 95 % interval)")
      .xlabel(xl)
      .ylabel(unit_label(d));
  std::map<std::string, std::vector<std::array<double, 4>>> series;  // label -> (x, mean, lo, hi)
  for (std::size_t g = 0; g < gs.size(); ++g) {
    std::string others;
    for (std::size_t b = 0; b < p.sweep.axes.size(); ++b)
      if (b != a)
        others += (others.empty() ? "" : ", ") + p.sweep.axes[b].key + " = " + p.sweep.groups[g].values[b];
    for (const Metric& mt : metrics) {
      if (mt.def != &d) continue;
      double x;
      std::string label = others;
      if (a == std::string::npos) {
        x = mt.g;
      } else {
        const auto v = numeric(p.sweep.groups[g].values[a]);
        if (!v) return;
        x = *v;
        if (d.per_g()) label = (label.empty() ? "" : label + ", ") + g_label(mt.g) + " g";
      }
      const auto it = gs[g].stats.find(mt.name);
      if (it == gs[g].stats.end() || it->second.n == 0) continue;
      const analysis::SampleStats& s = it->second;
      series[label].push_back({x, s.mean, s.no_interval.empty() ? s.ci95_low : s.mean,
                               s.no_interval.empty() ? s.ci95_high : s.mean});
    }
  }
  if (series.empty()) return;
  for (auto& [label, pts] : series) {
    std::sort(pts.begin(), pts.end());
    const plot::Color c = ax.peek_color();
    std::vector<double> x, y;
    for (const auto& q : pts) {
      x.push_back(q[0]);
      y.push_back(q[1]);
      const std::vector<double> ex = {q[0], q[0]}, ey = {q[2], q[3]};
      ax.line(ex, ey, {.color = c, .width = 1.0});
    }
    ax.line(x, y, {.label = label.empty() ? std::string("mean") : label, .color = c,
                   .marker = plot::Marker::Circle});
  }
  plot::save(fig, stem);
}

// The final surface profiles of a group's seeds at one g-level, with their mean.
bool profiles_figure(const SweepPlan& p, const GroupStats& gs, std::size_t group, double g,
                     const std::string& stem) {
  std::vector<double> x0;
  std::vector<std::vector<double>> ys;
  plot::Figure fig;
  auto& ax = fig.axes();
  ax.title("Surface profiles at the final throw, " + g_label(g) + " g: " + p.sweep.groups[group].label)
      .xlabel("x (mm)")
      .ylabel("dy (mm)");
  for (std::size_t m : gs.done) {
    const std::string run = member_dir(p, m) + "/" + fault_dir_name(g);
    if (!fs::exists(run + "/" + layout::kProfiles)) continue;
    const ProfileSet ps = read_profiles(run);
    if (ps.dy_m.empty() || ps.x_m.empty()) continue;
    std::vector<double> x, y;
    for (std::size_t i = 0; i < ps.x_m.size(); ++i) {
      x.push_back(ps.x_m[i] * 1e3);
      y.push_back(ps.dy_m.back()[i] * 1e3);
    }
    if (x0.empty()) x0 = x;
    // onto the first member's samples (rows next to a moved wall may be missing), linearly
    std::vector<double> yi(x0.size(), std::nan(""));
    for (std::size_t i = 0; i < x0.size(); ++i) {
      const auto it = std::lower_bound(x.begin(), x.end(), x0[i]);
      if (it == x.end()) continue;
      const std::size_t k = static_cast<std::size_t>(it - x.begin());
      if (x[k] == x0[i]) yi[i] = y[k];
      else if (k > 0) yi[i] = y[k - 1] + (y[k] - y[k - 1]) * (x0[i] - x[k - 1]) / (x[k] - x[k - 1]);
    }
    ys.push_back(yi);
    ax.line(x, y, {.label = "seed " + std::to_string(p.sweep.members[m].seed),
                   .color = plot::Color::gray(0.55), .width = 0.8});
  }
  if (ys.empty()) return false;
  std::vector<double> mean(x0.size(), 0.0);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    std::size_t n = 0;
    for (const auto& y : ys)
      if (std::isfinite(y[i])) mean[i] += y[i], ++n;
    mean[i] = n ? mean[i] / static_cast<double>(n) : std::nan("");
  }
  ax.line(x0, mean, {.label = "mean of " + std::to_string(ys.size()) + " seeds",
                     .color = plot::cycle_color(0), .width = 2.0});
  plot::save(fig, stem);
  return true;
}

// Every member's values as the statistics read them (members.csv), and each group's statistics.
struct Collected {
  std::vector<Metric> metrics;
  std::vector<GroupStats> gs;       // per group
  std::vector<std::vector<TrendResult>> trends;  // per group, from gs
  std::vector<std::string> failed;  // failed members' folder names
  std::string members_csv;
  std::size_t done() const {
    std::size_t n = 0;
    for (const GroupStats& g : gs) n += g.done.size();
    return n;
  }
};

Collected collect(const SweepPlan& p) {
  Collected C;
  C.metrics = metrics_of(p);
  C.gs.resize(p.sweep.groups.size());
  const std::vector<Metric>& metrics = C.metrics;
  std::vector<GroupStats>& gs = C.gs;
  std::map<std::string, JsonValue> cache;
  // members.csv: every member's values, as the statistics read them
  std::string& mcsv = C.members_csv;
  mcsv = "member,name,group,seed,status";
  for (const Metric& mt : metrics) { mcsv += ","; mcsv += mt.name; }
  mcsv += "\n";
  std::vector<std::string>& failed = C.failed;
  for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
    for (std::size_t m : p.sweep.groups[g].members) {
      const bool done = sweep_member_done(p, m);
      const std::string status = done ? "done" : sweep_member_failed(p, m) ? "failed" : "not finished";
      if (status == "failed") failed.push_back(p.sweep.members[m].name);
      mcsv += std::to_string(m) + "," + csv_field(p.sweep.members[m].name) + "," +
              std::to_string(g) + "," + std::to_string(p.sweep.members[m].seed) + "," + status;
      if (done) gs[g].done.push_back(m);
      for (const Metric& mt : metrics) {
        std::optional<double> v;
        if (done) v = member_value(member_dir(p, m), mt, cache);
        if (!v && done) ++gs[g].missing[mt.name];
        if (done) gs[g].by_member[mt.name].push_back(v ? *v : std::nan(""));
        mcsv += ",";
        mcsv += (v ? json_number(*v) : std::string());
      }
      mcsv += "\n";
    }
    for (const Metric& mt : metrics) {  // the members that had the value, in member order
      std::vector<double> have;
      if (const auto it = gs[g].by_member.find(mt.name); it != gs[g].by_member.end())
        for (double x : it->second)
          if (!std::isnan(x)) have.push_back(x);
      gs[g].stats[mt.name] = analysis::sample_stats(have);
    }
    C.trends.push_back(group_trends(metrics, gs[g]));
  }
  return C;
}

Json metrics_json(const std::vector<Metric>& metrics, GroupStats& gs) {
  Json ms = Json::object();
  for (const Metric& mt : metrics) {
    const analysis::SampleStats& s = gs.stats[mt.name];
    Json x = Json::object();
    x.set("n", s.n);
    x.set("missing", gs.missing[mt.name]);
    x.set("mean", s.n ? Json(s.mean) : Json());
    x.set("sd", s.n >= 2 ? Json(s.sd) : Json());
    x.set("min", s.n ? Json(s.min) : Json());
    x.set("max", s.n ? Json(s.max) : Json());
    x.set("ci95_low", s.no_interval.empty() ? Json(s.ci95_low) : Json());
    x.set("ci95_high", s.no_interval.empty() ? Json(s.ci95_high) : Json());
    if (!s.no_interval.empty()) x.set("ci95_note", s.no_interval);
    ms.set(mt.name, std::move(x));
  }
  return ms;
}

Json trends_json(const std::vector<TrendResult>& trends) {
  Json tr = Json::object();
  tr.set("judged", !trends.empty());
  for (const TrendResult& r : trends) {
    Json one = Json::object();
    one.set("order", analysis::order_name(r.trend.order));
    Json diffs = Json::array();
    for (const analysis::TrendDifference& d : r.trend.differences) {
      Json x = Json::object();
      x.set("extreme_g", d.extreme_g);
      x.set("other_g", d.other_g);
      const analysis::SampleStats& s = d.difference;
      x.set("n", s.n);
      x.set("mean", s.n ? Json(s.mean) : Json());
      x.set("ci95_low", s.no_interval.empty() ? Json(s.ci95_low) : Json());
      x.set("ci95_high", s.no_interval.empty() ? Json(s.ci95_high) : Json());
      x.set("order", analysis::order_name(d.order));
      diffs.push(std::move(x));
    }
    one.set("differences", std::move(diffs));
    tr[r.def->key].set(r.def->family, std::move(one));
  }
  return tr;
}

// sweep/summary.json (docs/outputs.md, "Sweep").
Json summary_json(const SweepPlan& p, const std::string& scheduler, Collected& C) {
  const std::string sdir = sweep_dir(p);
  const std::vector<Metric>& metrics = C.metrics;
  std::vector<GroupStats>& gs = C.gs;
  Json j = Json::object();
  j.set("sweep", p.sweep.path);
  j.set("base", p.sweep.base_path);
  j.set("scheduler", scheduler);
  if (fs::exists(sdir + "/jobs.json")) {
    const JsonValue jobs = read_json(sdir + "/jobs.json");
    Json jj = Json::object();
    for (const char* k : {"beds", "members", "report"})
      if (const JsonValue* v = jobs.get(k); v && v->type() == JsonValue::Type::String) jj.set(k, v->string());
    j.set("jobs", std::move(jj));
  }
  j.set("combine", p.sweep.zip ? "zip" : "grid");
  std::vector<std::string> keys;
  for (const SweepAxis& a : p.sweep.axes) keys.push_back(a.key);
  j.set("varied", Json::array(keys));
  j.set("seeds", Json::array(std::vector<long>(p.sweep.seeds.begin(), p.sweep.seeds.end())));
  j.set("members_total", p.sweep.members.size());
  j.set("members_done", C.done());
  j.set("members_failed", Json::array(C.failed));
  j.set("beds", p.beds.size());
  Json defs = Json::object();
  for (const Metric& mt : metrics) {
    Json d = Json::object();
    d.set("label", mt.def->label);
    d.set("unit", mt.def->unit);
    d.set("source", mt.file + ": " + mt.def->path);
    if (mt.def->per_g()) d.set("g_level", mt.g);
    defs.set(mt.name, std::move(d));
  }
  j.set("metric_definitions", std::move(defs));
  Json groups = Json::array();
  for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
    const SweepGroup& grp = p.sweep.groups[g];
    Json e = Json::object();
    e.set("label", grp.label);
    Json vals = Json::object();
    for (std::size_t a = 0; a < p.sweep.axes.size(); ++a) vals.set(p.sweep.axes[a].key, value_json(grp.values[a]));
    e.set("values", std::move(vals));
    std::vector<std::string> names;
    for (std::size_t m : grp.members) names.push_back(p.sweep.members[m].name);
    e.set("members", Json::array(names));
    e.set("n", gs[g].done.size());
    e.set("metrics", metrics_json(metrics, gs[g]));
    e.set("trends", trends_json(C.trends[g]));
    groups.push(std::move(e));
  }
  j.set("groups", std::move(groups));
  return j;
}

// sweep/summary.csv: one row per group.
std::string summary_csv(const SweepPlan& p, Collected& C) {
  const std::vector<Metric>& metrics = C.metrics;
  std::vector<GroupStats>& gs = C.gs;
  std::string csv = "group,label";
  for (const SweepAxis& a : p.sweep.axes) { csv += ","; csv += csv_field(a.key); }
  csv += ",members,members_done";
  for (const Metric& mt : metrics)
    for (const char* st : {"n", "missing", "mean", "sd", "min", "max", "ci95_low", "ci95_high"})
      { csv += ","; csv += std::string(st) + "_" + mt.name; }
  csv += "\n";
  for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
    const SweepGroup& grp = p.sweep.groups[g];
    csv += std::to_string(g) + "," + csv_field(grp.label);
    for (const std::string& v : grp.values) { csv += ","; csv += csv_field(v); }
    csv += ",";
    csv += std::to_string(grp.members.size()) + "," + std::to_string(gs[g].done.size());
    for (const Metric& mt : metrics) {
      const analysis::SampleStats& s = gs[g].stats[mt.name];
      const auto num = [](bool ok, double v) { return ok && std::isfinite(v) ? json_number(v) : std::string(); };
      for (const std::string& f :
           {std::to_string(s.n), std::to_string(gs[g].missing[mt.name]), num(s.n > 0, s.mean),
            num(s.n > 1, s.sd), num(s.n > 0, s.min), num(s.n > 0, s.max),
            num(s.no_interval.empty(), s.ci95_low), num(s.no_interval.empty(), s.ci95_high)}) {
        csv += ',';
        csv += f;
      }
    }
    csv += "\n";
  }
  return csv;
}

// The report's overview and its statistics by group.
void statistics_sections(HtmlReport& rep, const SweepPlan& p, const std::string& scheduler,
                         const Collected& C) {
  const std::vector<Metric>& metrics = C.metrics;
  const std::vector<GroupStats>& gs = C.gs;
  std::vector<std::string> keys;
  for (const SweepAxis& a : p.sweep.axes) keys.push_back(a.key);
  rep.section("Overview");
  rep.key_values({{"sweep file", p.sweep.path},
                  {"base experiment", p.sweep.base_path},
                  {"varied", keys.empty() ? std::string("the seed only") : [&] {
                     std::string s;
                     for (const std::string& k : keys) s += (s.empty() ? "" : ", ") + k;
                     return s + (p.sweep.zip ? " (zipped)" : " (grid)");
                   }()},
                  {"seeds", static_cast<long>(p.sweep.seeds.size())},
                  {"members finished", std::to_string(C.done()) + " of " + std::to_string(p.sweep.members.size())},
                  {"distinct beds", static_cast<long>(p.beds.size())},
                  {"scheduler", scheduler}});
  if (!C.failed.empty()) {
    std::vector<std::string> b;
    for (const std::string& f : C.failed) b.push_back(f + ": see members/" + f + "/member.log");
    rep.paragraph("Failed members (left out of the statistics):");
    rep.bullets(b);
  }
  rep.section("Statistics by group");
  rep.paragraph("Each cell: mean ± standard deviation (n − 1) [95 % interval, Student t with n − 1 "
                "degrees of freedom] (n members with the value). Values are at model scale.");
  for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
    Table t;
    t.caption = "Group " + std::to_string(g) + ": " + p.sweep.groups[g].label;
    t.header = {"metric", "n", "mean", "sd", "min", "max", "95 % low", "95 % high"};
    for (const Metric& mt : metrics) {
      const analysis::SampleStats& s = gs[g].stats.at(mt.name);
      const auto cell = [](bool ok, double v) { return ok && std::isfinite(v) ? Cell(v) : Cell("–"); };
      t.add_row({mt.name, static_cast<long>(s.n), cell(s.n > 0, s.mean), cell(s.n > 1, s.sd),
                 cell(s.n > 0, s.min), cell(s.n > 0, s.max), cell(s.no_interval.empty(), s.ci95_low),
                 cell(s.no_interval.empty(), s.ci95_high)});
    }
    rep.table(t);
  }
}

// The report's "Against the paper" section; returns sweep/trends.csv.
std::string trends_section(HtmlReport& rep, const SweepPlan& p, const Collected& C) {
  rep.section("Against the paper: the trends between g-levels, over the seeds");
  rep.paragraph(
      "The paper (centrifuge and PFC2D alike) finds the widest shear band and the steepest "
      "surface slopes at 1 g and the narrowest band at 80 g. Each statement is judged here on "
      "the seeds' paired differences: one seed's bed faulted at two g-levels is one pair, so the "
      "bed-to-bed scatter both runs share cancels. Each row: the mean difference "
      "value(extreme g) - value(other g) and its 95 % interval (Student t, n - 1); 'expected' "
      "when the interval lies on the paper's side of zero, 'opposite' when it lies on the other, "
      "'unresolved' when it contains zero, 'not judged' with fewer than two pairs. A statement "
      "holds only when every difference it needs is 'expected'. The band is measured three ways: "
      "band_width, the paper's hinge method (horizontal, by layer); band_thickness, "
      "perpendicular to the band from the strain field; and slip_thickness, the zone that "
      "carries the middle 80 % of the slip across the band, perpendicular, disk by disk with "
      "no smoothing length (the one measure that does not widen with the analysis's grain).");
  std::string tcsv = "group,statement,metric,extreme_g,other_g,n,mean_difference,ci95_low,ci95_high,order,statement_order\n";
  for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
    const std::vector<TrendResult>& trends = C.trends[g];
    if (trends.empty()) {
      rep.paragraph("Group " + std::to_string(g) + " (" + p.sweep.groups[g].label +
                    "): fewer than two g-levels, no trend to judge.");
      continue;
    }
    Table t;
    t.caption = "Group " + std::to_string(g) + ": " + p.sweep.groups[g].label;
    t.header = {"statement", "measured by", "difference", "n", "mean", "95 % low", "95 % high",
                "order", "statement holds"};
    for (const TrendResult& r : trends) {
      for (const analysis::TrendDifference& td : r.trend.differences) {
        const analysis::SampleStats& d = td.difference;
        const auto cell = [](bool ok, double v) { return ok && std::isfinite(v) ? Cell(v) : Cell("–"); };
        const bool ci = d.no_interval.empty();
        t.add_row({r.def->statement, unit_label(*r.metric),
                   g_label(td.extreme_g) + " g − " + g_label(td.other_g) + " g",
                   static_cast<long>(d.n), cell(d.n > 0, d.mean), cell(ci, d.ci95_low),
                   cell(ci, d.ci95_high), analysis::order_name(td.order),
                   analysis::order_name(r.trend.order)});
        const auto num = [](bool ok, double v) { return ok && std::isfinite(v) ? json_number(v) : std::string(); };
        tcsv += std::to_string(g) + "," + r.def->key + "," + r.def->family + "," +
                json_number(td.extreme_g) + "," + json_number(td.other_g) + "," +
                std::to_string(d.n) + "," + num(d.n > 0, d.mean) + "," +
                num(ci, d.ci95_low) + "," + num(ci, d.ci95_high) + "," +
                analysis::order_name(td.order) + "," + analysis::order_name(r.trend.order) + "\n";
      }
    }
    rep.table(t);
  }
  return tcsv;
}

// The figures (when the base experiment draws them) and their place in the report.
void figures_section(HtmlReport& rep, const SweepPlan& p, const Collected& C) {
  const std::string sdir = sweep_dir(p);
  const std::vector<Metric>& metrics = C.metrics;
  const std::vector<GroupStats>& gs = C.gs;
  rep.section("Figures");
  const bool draw = p.sweep.base.output.figures;
  std::vector<std::pair<std::string, std::string>> figs;  // stem, caption
  if (draw) {
    for (const MetricDef& d : kMetrics) {
      for (std::size_t a = 0; a < p.sweep.axes.size(); ++a) {
        const std::string stem = sdir + "/figures/" + d.family + "_vs_" + p.sweep.axes[a].key;
        errorbar_figure(p, metrics, gs, d, a, stem);
        if (fs::exists(stem + ".svg")) figs.emplace_back(stem, std::string(d.label) + " against " + p.sweep.axes[a].key);
      }
      if (d.per_g()) {
        const std::string stem = sdir + "/figures/" + d.family + "_vs_g_level";
        errorbar_figure(p, metrics, gs, d, std::string::npos, stem);
        if (fs::exists(stem + ".svg")) figs.emplace_back(stem, std::string(d.label) + " by g-level");
      }
    }
    for (std::size_t g = 0; g < p.sweep.groups.size(); ++g) {
      std::set<double> levels;
      for (std::size_t m : p.sweep.groups[g].members)
        for (double x : p.sweep.members[m].config.fault.g_levels) levels.insert(x);
      for (double lv : levels) {
        const std::string stem = sdir + "/figures/profiles_group" + std::to_string(g) + "_" + g_label(lv) + "g";
        if (profiles_figure(p, gs[g], g, lv, stem))
          figs.emplace_back(stem, "Final surface profiles of the seeds of group " + std::to_string(g) +
                                      " (" + p.sweep.groups[g].label + ") at " + g_label(lv) + " g, and their mean");
      }
    }
  }
  for (const auto& [stem, caption] : figs) rep.svg(read_file(stem + ".svg"), caption);
  if (figs.empty()) rep.paragraph(draw ? "No finished member to draw." : "output.figures is false in the base experiment.");
}

}  // namespace

std::string write_sweep_report(const SweepPlan& p, const std::string& scheduler) {
  const std::string sdir = sweep_dir(p);
  fs::create_directories(sdir + "/figures");
  Collected C = collect(p);
  write_file_atomic(sdir + "/members.csv", C.members_csv);
  write_json(sdir + "/summary.json", summary_json(p, scheduler, C));
  write_file_atomic(sdir + "/summary.csv", summary_csv(p, C));
  HtmlReport rep("scarp sweep: " + fs::path(p.sweep.path).filename().string());
  statistics_sections(rep, p, scheduler, C);
  write_file_atomic(sdir + "/trends.csv", trends_section(rep, p, C));
  figures_section(rep, p, C);
  rep.footer("scarp " SCARP_VERSION " sweep; per-member values: members.csv; statistics: summary.json, summary.csv");
  rep.write(sdir + "/report.html");
  return sdir + "/summary.json";
}

}  // namespace scarp
