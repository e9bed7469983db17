#include "io/run_log.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "engine/errors.h"

namespace scarp {

namespace {

// A one-line field: newlines would break the log's line structure.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

std::string RunLog::utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

RunLog::RunLog(const std::string& dir, const RunInfo& info)
    : path_((std::filesystem::path(dir) / "run.log").string()) {
  f_ = std::fopen(path_.c_str(), "a");
  if (!f_) throw RunError("cannot write " + path_ + ": " + std::strerror(errno));
  char host[256] = "?";
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
  std::string h;
  h += "==== scarp " + one_line(info.version) + " run " + (info.resumed ? "resumed" : "started") +
       " " + utc_now() + " ====\n";
  if (!info.command_line.empty()) h += "command: " + one_line(info.command_line) + "\n";
  h += "host: " + std::string(host) + ", pid " + std::to_string(::getpid()) + "\n";
  h += "seed: " + std::to_string(info.seed) + "\n";
  h += "threads: " + std::to_string(info.threads) + "\n";
  if (!info.fingerprint.empty()) h += "fingerprint: " + one_line(info.fingerprint) + "\n";
  h += "---- resolved configuration ----\n" + info.config_toml;
  if (!info.config_toml.empty() && info.config_toml.back() != '\n') h += "\n";
  h += "---- end of configuration ----\n";
  write(h);
}

RunLog::~RunLog() {
  if (f_) std::fclose(f_);
}

void RunLog::write(const std::string& s) {
  if (std::fwrite(s.data(), 1, s.size(), f_) != s.size() || std::fflush(f_) != 0)
    throw RunError("cannot write " + path_ + ": " + std::strerror(errno));
}

void RunLog::event(const std::string& stage, const std::string& text) {
  write(utc_now() + " [" + one_line(stage) + "] " + one_line(text) + "\n");
}

void RunLog::warning(const std::string& stage, const std::string& text) {
  event(stage, "warning: " + text);
}

}  // namespace scarp
