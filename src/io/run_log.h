// The run log, <dir>/run.log beside the outputs: what ran (scarp version, start time, the exact
// resolved configuration, seed, threads) and what happened (stage events, warnings), one
// timestamped line per event, flushed at once so the log survives a crash.  A resumed run
// appends to the same log.
#pragma once

#include <cstdio>
#include <string>

namespace scarp {

struct RunInfo {
  std::string version;       // SCARP_VERSION (io does not see the compile definition)
  std::string command_line;  // how scarp was invoked
  std::string config_toml;   // dump_experiment() of the resolved configuration
  std::string fingerprint;
  unsigned long seed = 0;
  int threads = 0;           // the thread count actually used
  bool resumed = false;
};

class RunLog {
 public:
  // Opens (appends to) <dir>/run.log and writes the run's header.  Throws RunError (one line)
  // when the file cannot be written.
  RunLog(const std::string& dir, const RunInfo& info);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  // "2025-01-02T03:04:05Z [stage] text"
  void event(const std::string& stage, const std::string& text);
  void warning(const std::string& stage, const std::string& text);  // "[stage] warning: text"
  const std::string& path() const { return path_; }

  static std::string utc_now();  // ISO 8601, seconds, UTC

 private:
  void write(const std::string& s);
  std::string path_;
  std::FILE* f_ = nullptr;
};

}  // namespace scarp
