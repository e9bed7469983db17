// Child processes for the sweep (src/experiment/sweep.h): a member run with its output in a log
// file, and short commands (sbatch, squeue, sacct) whose output is read.  No shell: argv is
// passed as it is.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace scarp {

// Starts argv[0] (a path, or a name looked up in PATH) with stdout and stderr appended to
// `log_path` and stdin from /dev/null.  die_with_parent: the child gets SIGTERM when this
// process dies (Linux PR_SET_PDEATHSIG), so a killed sweep leaves no runs behind.  Throws
// RunError when the process cannot be created; a program that cannot be executed exits 127
// with the reason in the log.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log_path,
                   bool die_with_parent = true);

// The exit status of a finished child: its exit code, or 128 + the signal that ended it.
int exit_status(int wait_status);
// Waits for `pid` and returns exit_status().
int wait_for(pid_t pid);

struct Captured {
  int status = -1;  // exit_status(); 127: could not be executed
  std::string out, err;
};
// Runs argv to its end and returns what it wrote.
Captured run_captured(const std::vector<std::string>& argv);

// Whether `name` is an executable in PATH (or a path to one).
bool program_available(const std::string& name);

// The last `n` lines of a text file ("" when it cannot be read).
std::string last_lines(const std::string& path, std::size_t n);

}  // namespace scarp
