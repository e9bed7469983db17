// Bad input reaches the user as ONE line on stderr naming the file and line (or the option),
// and a non-zero exit status; never a crash, a stack of messages or a silent success.  Each
// case runs the real `scarp` binary (SCARP_BINARY) with stderr captured to a temporary file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "support/test_files.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;        // exit status, or -1 if it did not exit normally
  bool signaled = false;  // killed by a signal (a crash)
  std::string out, err;
};

using scarp::test::slurp;

std::string quote(const std::string& s) {  // for /bin/sh
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scarp_bad_input_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = quote(SCARP_BINARY) + " " + args + " >" + quote(out.string()) +
                            " 2>" + quote(err.string());
    const int rc = std::system(cmd.c_str());
    Result r;
    if (rc != -1 && WIFEXITED(rc)) r.status = WEXITSTATUS(rc);
    // the shell reports a child killed by signal N as exit status 128 + N
    r.signaled = (rc != -1 && WIFSIGNALED(rc)) || r.status > 128;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  // Non-zero exit, exactly one non-empty line on stderr, containing every needle.
  static void expect_one_line_error(const Result& r, std::initializer_list<std::string> needles) {
    EXPECT_FALSE(r.signaled) << "crashed; stderr: " << r.err;
    EXPECT_NE(r.status, 0) << "stderr: " << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.back(), '\n') << r.err;
    const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
    EXPECT_EQ(lines, 1) << "stderr was:\n" << r.err;
    EXPECT_GT(r.err.size(), 1u);
    for (const std::string& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
  }

  fs::path dir_;
};

const char* kHeader = "x_m,y_m,r_m\n";

}  // namespace

TEST_F(BadInput, MissingBedFile) {
  const fs::path p = dir_ / "no_such_bed.csv";
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string()});
}

TEST_F(BadInput, NonNumberCell) {
  const fs::path p =
      write("bed.csv", std::string(kHeader) + "0.0,0.01,0.001\n0.01,abc,0.001\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":3:", "abc"});
}

TEST_F(BadInput, WrongColumnCount) {
  const fs::path p = write("bed.csv", std::string(kHeader) +
                                          "0.0,0.01,0.001\n# a comment\n\n0.01,0.02\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":5:"});
}

TEST_F(BadInput, NegativeRadius) {
  const fs::path p =
      write("bed.csv", std::string(kHeader) + "0.0,0.01,0.001\n0.01,0.01,-0.001\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":3:", "radius"});
}

TEST_F(BadInput, ZeroRadius) {
  const fs::path p = write("bed.csv", std::string(kHeader) + "0.0,0.01,0\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":2:", "radius"});
}

TEST_F(BadInput, NanRadius) {
  const fs::path p =
      write("bed.csv", std::string(kHeader) + "0.0,0.01,0.001\n0.01,0.01,nan\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":3:"});
}

TEST_F(BadInput, InfinitePosition) {
  const fs::path p = write("bed.csv", std::string(kHeader) + "inf,0.01,0.001\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string() + ":2:"});
}

TEST_F(BadInput, MissingColumn) {
  const fs::path p = write("bed.csv", "x_m,y_m\n0.0,0.01\n");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string(), "r_m"});
}

TEST_F(BadInput, EmptyFile) {
  const fs::path p = write("bed.csv", "");
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string()});
}

TEST_F(BadInput, NoDisks) {
  const fs::path p = write("bed.csv", kHeader);
  const Result r = run("bench --steps 2 --bed " + quote(p.string()));
  expect_one_line_error(r, {p.string()});
}

TEST_F(BadInput, UnknownOption) {
  const Result r = run("bench --bogus");
  expect_one_line_error(r, {"--bogus"});
}

TEST_F(BadInput, UnknownCommand) {
  const Result r = run("frobnicate");
  expect_one_line_error(r, {"frobnicate"});
}

TEST_F(BadInput, BadOptionValues) {
  const fs::path p = write("bed.csv", std::string(kHeader) + "0.0,0.01,0.001\n");
  const std::string bed = " --bed " + quote(p.string());
  expect_one_line_error(run("bench --steps=0" + bed), {"--steps"});
  expect_one_line_error(run("bench --steps=-5" + bed), {"--steps"});
  expect_one_line_error(run("bench --dt=0" + bed), {"--dt"});
  expect_one_line_error(run("bench --threads=0" + bed), {"--threads"});
  expect_one_line_error(run("bench --steps=ten" + bed), {"--steps"});
}

TEST_F(BadInput, GoodInputRuns) {
  // Control: a valid two-disk bed runs and exits 0 with nothing on stderr.
  const fs::path p =
      write("bed.csv", std::string(kHeader) + "0.0,0.00149,0.00149\n0.01,0.00149,0.00149\n");
  const Result r = run("bench --steps 3 --json --bed " + quote(p.string()));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("\"particles\": 2"), std::string::npos) << r.out;
  // every key the issue names, and the lane split (one lane: a 2-disk bed runs serially)
  for (const char* key : {"\"steps\": 3", "\"threads\": 1", "\"particle_steps_per_s\": ",
                          "\"mean_contacts\": ", "\"peak_rss_bytes_per_particle\": ",
                          "\"lane_balls\": [2]"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " not in " << r.out;
}

TEST_F(BadInput, BadMeasuredDataIsRefusedBeforeAnyStage) {
  // The measured-data CSVs an experiment names are read when it is loaded: a bad one stops the
  // command with one line naming the CSV and its line, before the stage makes its folder.
  const fs::path settle = write("settle.csv", "g_level,settlement_mm\n1,0\n10,-nan\n");
  const fs::path exp =
      write("exp.toml", "[calibration]\nmeasured_csv = \"" + settle.string() + "\"\n");
  const fs::path out = dir_ / "out";
  Result r = run("calibrate " + quote(exp.string()) + " --quiet --out " + quote(out.string()));
  expect_one_line_error(r, {exp.string() + ":2:16: 'calibration.measured_csv': ",
                            settle.string() + ":3: column 'settlement_mm': value is not finite"});
  EXPECT_FALSE(fs::exists(out / "calibrate"));

  const fs::path prof = write("profiles.csv", "x_mm,dy_mm,g_level\n0,1,80\n");
  write("exp.toml", "[output]\nmeasured_profiles_csv = \"" + prof.string() + "\"\n");
  r = run("analyze " + quote(exp.string()));
  expect_one_line_error(r, {"'output.measured_profiles_csv': ",
                            prof.string() + ":1: missing column 'throw_mm'"});

  // --grain-m: one fault run's lengths, a positive length
  write("exp.toml", "name = \"x\"\n");
  r = run("analyze " + quote(exp.string()) + " --grain-m 0.003");
  expect_one_line_error(r, {"--grain-m, --slip-half-window-m and --slip-end-fraction apply to one fault run folder"});
  r = run("analyze " + quote(exp.string()) + " --slip-half-window-m 0.07");
  expect_one_line_error(r, {"apply to one fault run folder"});
  r = run("analyze " + quote(exp.string()) + " --slip-end-fraction 0.5");
  expect_one_line_error(r, {"--slip-end-fraction", "'0.5' must be in (0, 0.5)"});
  r = run("analyze " + quote(exp.string()) + " --slip-end-fraction 0");
  expect_one_line_error(r, {"--slip-end-fraction", "'0' must be in (0, 0.5)"});
  r = run("analyze " + quote(exp.string()) + " --slip-half-window-m -0.1");
  expect_one_line_error(r, {"--slip-half-window-m", "'-0.1' must be > 0"});
  // numeric options out of range: one short line naming the option and the bound
  r = run("analyze " + quote(exp.string()) + " --grain-m -1");
  expect_one_line_error(r, {"--grain-m", "'-1' must be > 0"});
  EXPECT_EQ(r.err.find("179769"), std::string::npos) << r.err;
  r = run("fault " + quote(exp.string()) + " --speed -0.5");
  expect_one_line_error(r, {"--speed", "'-0.5' must be >= 0"});
  r = run("bench --rolling-friction x");
  expect_one_line_error(r, {"--rolling-friction", "'x' is not a finite number"});
}
