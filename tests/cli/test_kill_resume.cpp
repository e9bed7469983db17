// A run killed with SIGKILL and started again resumes from its last checkpoint and ends in the
// same state, bit for bit, as a run that was never interrupted.  The real binary is killed at
// several points (after the 1st, 4th and 9th checkpoint of `scarp generate`, which spans both
// settling phases) and resumed each time; the final specimen files must be byte-identical.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/test_files.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

const char* kExperiment = R"(name = "kill-resume"
threads = 2
[specimen]
box_left_m = -0.02
box_right_m = 0.02
height_m = 0.02
layers = 4
disks_per_layer = 60
settle_max_steps = 400000
[consolidation]
measure_radius_m = 0.004
[output]
checkpoint_every_s = 1e-6
)";

using scarp::test::slurp;

std::vector<std::string> args_for(const fs::path& toml, const fs::path& out) {
  return {SCARP_BINARY, "generate", toml.string(), "--out", out.string(), "--quiet"};
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int run_to_end(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = spawn(args, log);
  if (pid < 0) return -1;
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Counts checkpoint writes by watching the checkpoint file's modification time change.
bool kill_after_checkpoints(const std::vector<std::string>& args, const fs::path& ckpt, int n,
                            const fs::path& log) {
  const pid_t pid = spawn(args, log);
  if (pid < 0) return false;
  int seen = 0;
  fs::file_time_type last{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;  // finished before the kill point
    std::error_code ec;
    const auto t = fs::last_write_time(ckpt, ec);
    if (!ec && t != last) {
      last = t;
      if (++seen >= n) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return false;
}

}  // namespace

TEST(KillResume, GenerateKilledAtSeveralPointsEndsBitIdentical) {
  const fs::path dir = fs::temp_directory_path() / ("scarp-kill-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path toml = dir / "exp.toml";
  std::ofstream(toml) << kExperiment;

  // the uninterrupted reference
  ASSERT_EQ(run_to_end(args_for(toml, dir / "ref"), dir / "ref.log"), 0) << slurp(dir / "ref.log");
  const std::string ref = slurp(dir / "ref" / "generate" / "specimen.scarp");
  ASSERT_FALSE(ref.empty());

  // killed three times, resumed each time, then run to the end
  const fs::path out = dir / "killed";
  const fs::path ckpt = out / "generate" / "generate.ckpt";
  int kills = 0;
  for (int n : {1, 4, 9})
    if (kill_after_checkpoints(args_for(toml, out), ckpt, n, dir / "killed.log")) ++kills;
  EXPECT_GE(kills, 2) << "the run finished before the kill points; make the bed slower to settle";
  ASSERT_EQ(run_to_end(args_for(toml, out), dir / "killed.log"), 0) << slurp(dir / "killed.log");
  const std::string resumed = slurp(out / "generate" / "specimen.scarp");
  EXPECT_EQ(resumed.size(), ref.size());
  EXPECT_TRUE(resumed == ref) << "the resumed run's specimen differs from the uninterrupted one";
  // the log says it resumed
  EXPECT_NE(slurp(out / "run.log").find("resumed"), std::string::npos);
  fs::remove_all(dir);
}
