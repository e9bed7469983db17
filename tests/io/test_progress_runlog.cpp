// The progress line and the run log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "engine/errors.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "io/run_log.h"

using namespace scarp;
namespace fs = std::filesystem;

namespace {
struct Fake {
  std::string out;
  double t = 100.0;
  Progress::Options opts(Progress::Mode m) {
    Progress::Options o;
    o.mode = m;
    o.write = [this](std::string_view s) { out += s; };
    o.clock = [this] { return t; };
    return o;
  }
};
}  // namespace

TEST(Progress, Durations) {
  EXPECT_EQ(Progress::format_duration(45), "45s");
  EXPECT_EQ(Progress::format_duration(725), "12m05s");
  EXPECT_EQ(Progress::format_duration(3 * 3600 + 20 * 60 + 5), "3h20m");
  EXPECT_EQ(Progress::format_duration(1e9), ">99h");
  EXPECT_EQ(Progress::format_duration(-1), "?");
}

TEST(Progress, TerminalRewritesOneLine) {
  Fake f;
  {
    Progress p(f.opts(Progress::Mode::terminal));
    p.begin("fault-40g", 0, 0.0);
    f.t += 10;
    p.throw_m(100000, 0.0125, 0.050, 0.200);
    f.t += 0.05;
    p.throw_m(100100, 0.0126, 0.050, 0.200);  // too soon: not drawn
    f.t += 10;
    p.throw_m(200000, 0.025, 0.050, 0.200);
    p.end("25 profiles");
  }
  EXPECT_EQ(f.out.find('\n'), f.out.size() - 1) << f.out;  // one line, ended once
  EXPECT_NE(f.out.find("\rfault-40g  step 100000  throw 12.50/50.00 mm (r 6.2%)  25%  10.0k steps/s  ETA 30s"),
            std::string::npos)
      << f.out;
  EXPECT_EQ(f.out.find("step 100100"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("\rfault-40g  step 200000  throw 25.00/50.00 mm (r 12.5%)  50%"), std::string::npos)
      << f.out;
  EXPECT_NE(f.out.find("\rfault-40g: finished at step 200000 after 20s, 25 profiles"), std::string::npos)
      << f.out;
}

TEST(Progress, PlainPrintsPeriodicLines) {
  Fake f;
  Progress p(f.opts(Progress::Mode::plain));
  p.begin("settle", 0);
  for (int i = 1; i <= 100; ++i) {
    f.t += 1;
    p.ratio(i * 1000, 1.0 / i, 0.01);
  }
  p.end();
  EXPECT_EQ(f.out.find('\r'), std::string::npos);
  // start, a line every 30 s (at 1, 31, 61, 91 s), end
  std::size_t lines = 0;
  for (char c : f.out) lines += c == '\n';
  EXPECT_EQ(lines, 6u) << f.out;
  EXPECT_NE(f.out.find("settle: started at step 0\n"), std::string::npos);
  EXPECT_NE(f.out.find("settle  step 31000  ratio 0.03226 (target 0.01)"), std::string::npos) << f.out;
}

TEST(Progress, QuietPrintsNothingAndNoteSurvives) {
  Fake f;
  {
    Progress p(f.opts(Progress::Mode::quiet));
    p.begin("x");
    p.update(1, 0.5, "half");
    p.note("warning");
    p.end();
  }
  EXPECT_EQ(f.out, "");
  Fake g;
  Progress p(g.opts(Progress::Mode::terminal));
  p.begin("x");
  p.update(1, 0.5, "half");
  p.note("scarp: warning: something");
  EXPECT_NE(g.out.find("\nscarp: warning: something\n") == std::string::npos ? g.out.find("\rscarp") : 0,
            std::string::npos);
  EXPECT_NE(g.out.find("scarp: warning: something\n\rx  step 1  half  50%"), std::string::npos) << g.out;
}

TEST(RunLog, HeaderConfigAndEvents) {
  const fs::path d = fs::temp_directory_path() / ("scarp_test_runlog_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  RunInfo info;
  info.version = "9.9.9";
  info.command_line = "scarp run exp.toml";
  info.config_toml = "name = \"study\"\n[fault]\ndip_deg = 60.0\n";
  info.fingerprint = "0123456789abcdef";
  info.seed = 20100817;
  info.threads = 2;
  {
    RunLog log(d.string(), info);
    log.event("fault-40g", "started");
    log.warning("fault-40g", "checkpoint ignored\nsecond line");
  }
  info.resumed = true;
  { RunLog again(d.string(), info); }
  const std::string t = read_file((d / "run.log").string());
  EXPECT_EQ(t.rfind("==== scarp 9.9.9 run started 20", 0), 0u) << t;
  EXPECT_NE(t.find("command: scarp run exp.toml\n"), std::string::npos);
  EXPECT_NE(t.find("seed: 20100817\nthreads: 2\nfingerprint: 0123456789abcdef\n"), std::string::npos) << t;
  EXPECT_NE(t.find("---- resolved configuration ----\nname = \"study\"\n[fault]\ndip_deg = 60.0\n---- end of configuration ----\n"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("Z [fault-40g] started\n"), std::string::npos) << t;
  EXPECT_NE(t.find("Z [fault-40g] warning: checkpoint ignored second line\n"), std::string::npos) << t;
  EXPECT_NE(t.find("==== scarp 9.9.9 run resumed "), std::string::npos) << t;  // appended
  EXPECT_THROW(RunLog((d / "missing" / "sub").string(), info), RunError);
  fs::remove_all(d);
}
