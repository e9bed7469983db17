// The scarp binary run from a test, its output captured (the CLI tests).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/test_files.h"

#ifndef SCARP_BINARY
#error "SCARP_BINARY is set by CMakeLists.txt for the test binaries"
#endif

namespace scarp::test {

struct CliRun {
  int status = -1;  // the exit status (-1: it did not exit normally)
  std::string out, err;
};

// SCARP_BINARY with `args` (shell words), stdout and stderr captured in files in `dir`.
inline CliRun run_scarp(const std::filesystem::path& dir, const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + SCARP_BINARY + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  if (rc != -1 && WIFEXITED(rc)) r.status = WEXITSTATUS(rc);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace scarp::test
