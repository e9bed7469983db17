#include "io/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/errors.h"

namespace scarp {

namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> v;
  for (const std::string& a : argv) v.push_back(const_cast<char*>(a.c_str()));
  v.push_back(nullptr);
  return v;
}

// In the child, between fork and exec: only async-signal-safe calls.
[[noreturn]] void exec_child(char* const* argv, int out_fd, int err_fd, bool die_with_parent,
                             pid_t parent) {
  if (die_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(143);  // the parent is already gone
  }
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, 0);
  dup2(out_fd, 1);
  dup2(err_fd, 2);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  execvp(argv[0], argv);
  const char* why = strerror(errno);
  const char* pre = "scarp: cannot execute ";
  (void)!write(2, pre, strlen(pre));
  (void)!write(2, argv[0], strlen(argv[0]));
  (void)!write(2, ": ", 2);
  (void)!write(2, why, strlen(why));
  (void)!write(2, "\n", 1);
  _exit(127);
}

}  // namespace

pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log_path,
                   bool die_with_parent) {
  if (argv.empty()) throw RunError("spawn_logged: no program");
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot open the log " + log_path + ": " + std::strerror(errno));
  std::vector<char*> v = c_argv(argv);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(v.data(), fd, fd, die_with_parent, parent);
  const int err = errno;
  close(fd);
  if (pid < 0) throw RunError("cannot start " + argv[0] + ": " + std::strerror(err));
  return pid;
}

int exit_status(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}

int wait_for(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  return exit_status(st);
}

Captured run_captured(const std::vector<std::string>& argv) {
  Captured c;
  char out_name[] = "/tmp/scarp_captured_out_XXXXXX";
  char err_name[] = "/tmp/scarp_captured_err_XXXXXX";
  const int out_fd = mkstemp(out_name);
  const int err_fd = mkstemp(err_name);
  if (out_fd < 0 || err_fd < 0) {
    if (out_fd >= 0) close(out_fd), unlink(out_name);
    if (err_fd >= 0) close(err_fd), unlink(err_name);
    throw RunError(std::string("cannot make a temporary file: ") + std::strerror(errno));
  }
  unlink(out_name);
  unlink(err_name);
  std::vector<char*> v = c_argv(argv);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(v.data(), out_fd, err_fd, false, parent);
  if (pid < 0) {
    close(out_fd);
    close(err_fd);
    throw RunError("cannot start " + argv[0] + ": " + std::strerror(errno));
  }
  c.status = wait_for(pid);
  const auto slurp = [](int fd) {
    std::string s;
    lseek(fd, 0, SEEK_SET);
    char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(n));
    close(fd);
    return s;
  };
  c.out = slurp(out_fd);
  c.err = slurp(err_fd);
  return c;
}

bool program_available(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');)
    if (!dir.empty() && access((dir + "/" + name).c_str(), X_OK) == 0) return true;
  return false;
}

std::string last_lines(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) {
    lines.push_back(std::move(l));
    if (lines.size() > n) lines.erase(lines.begin());
  }
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

}  // namespace scarp
