// `scarp sweep` through the real binary on tiny sweeps: the grid expands as documented, each
// distinct bed is made once and shared by the members that fault it, the group statistics are
// those computed by hand from the members' own summaries, a killed sweep resumes to the same
// summary, and a failing member is reported while the others finish.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "io/json_reader.h"
#include "sweep_support.h"

extern char** environ;

using namespace scarp;
using namespace scarp::sweep_test;
using test::slurp;
using test::TempDir;

namespace {

// A metric of one member's summaries, as the sweep documents it (docs/outputs.md).
double member_metric(const fs::path& member, const std::string& file, const std::string& key) {
  const JsonValue j = read_json((member / file).string());
  const JsonValue* v = j.find(key);
  return v && v->is_number() ? v->number() : std::nan("");
}

}  // namespace

TEST(SweepCli, GridSharesBedsAndGivesHandComputedStatistics) {
  TempDir t("sweep_grid");
  write(t.path / "tiny.toml", tiny_experiment());
  write(t.path / "sweep.toml",
        "base = \"tiny.toml\"\nout = \"" + (t.path / "out").string() +
            "\"\nseeds = 2\n[vary]\n\"fault.dip_deg\" = [45, 60]\n");
  const CliRun r = run_scarp(t.path, "sweep '" + (t.path / "sweep.toml").string() + "' --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = t.path / "out";

  // the grid: dips outermost, then the seeds (the base seed and the next)
  const std::string plan = slurp(out / "sweep/plan.csv");
  const std::vector<std::string> names = {"dip_deg=45_seed=20100817", "dip_deg=45_seed=20100818",
                                          "dip_deg=60_seed=20100817", "dip_deg=60_seed=20100818"};
  std::size_t at = 0;
  for (const std::string& n : names) {
    const std::size_t k = plan.find("," + n + ",", at);
    ASSERT_NE(k, std::string::npos) << n << " in order in\n" << plan;
    at = k;
  }
  // two seeds -> two beds for four members; each member faulted a copy of its bed
  std::vector<fs::path> beds;
  for (const auto& e : fs::directory_iterator(out / "beds")) beds.push_back(e.path());
  ASSERT_EQ(beds.size(), 2u);
  for (const std::string& n : names) {
    const fs::path m = out / "members" / n;
    EXPECT_TRUE(fs::exists(m / "sweep.done")) << n;
    const std::string spec = slurp(m / "generate/specimen.scarp");
    const std::string cons = slurp(m / "consolidate/specimen_4g.scarp");
    int same = 0;
    for (const fs::path& b : beds)
      same += spec == slurp(b / "generate/specimen.scarp") &&
              cons == slurp(b / "consolidate/specimen_4g.scarp");
    EXPECT_EQ(same, 1) << n << ": its bed's stages, byte for byte";
    // the member's run reused them instead of running them
    const std::string log = slurp(m / "run.log");
    EXPECT_NE(log.find("generate (finished before"), std::string::npos) << log;
    EXPECT_NE(log.find("consolidate (finished before)"), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(m / "fault-4g/analysis/summary.json"));
  }
  // members of one seed share a bed; the seeds' beds differ
  EXPECT_EQ(slurp(out / "members" / names[0] / "generate/specimen.scarp"),
            slurp(out / "members" / names[2] / "generate/specimen.scarp"));
  EXPECT_NE(slurp(out / "members" / names[0] / "generate/specimen.scarp"),
            slurp(out / "members" / names[1] / "generate/specimen.scarp"));

  // the statistics, by hand: n = 2, sd = |a - b| / sqrt(2), t(0.975, 1) = 12.7062047361747
  const JsonValue s = read_json((out / "sweep/summary.json").string());
  EXPECT_EQ(s.get("scheduler")->string(), "local");
  const auto& groups = s.get("groups")->items();
  ASSERT_EQ(groups.size(), 2u);
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"band_width_4g_mm", "fault-4g/analysis/summary.json:distortion_zone.mean_band_width_mm"},
      {"hinge_width_4g_mm", "fault-4g/analysis/summary.json:distortion_zone.mean_width_mm"},
      {"zone_start_x_4g_mm", "fault-4g/analysis/summary.json:surface.zone_start_x_mm"},
      {"max_slope_4g_deg", "fault-4g/analysis/summary.json:surface.max_slope_deg"},
      {"near_surface_dip_4g_deg", "fault-4g/analysis/summary.json:distortion_zone.near_surface_dip_deg"},
      {"band_thickness_4g_mm", "fault-4g/analysis/summary.json:band_from_strain.mean_band_thickness_mm"},
      {"slip_thickness_4g_mm", "fault-4g/analysis/summary.json:band_from_slip.mean_band_thickness_mm"},
      {"slip_core_thickness_4g_mm", "fault-4g/analysis/summary.json:band_from_slip.mean_core_thickness_mm"},
      {"kappa_4g", "fault-4g/summary.json:kappa_mid_depth"},
      {"settlement_last_mm", "consolidate/summary.json:settlement_last_mm"}};
  for (std::size_t g = 0; g < 2; ++g) {
    const JsonValue& grp = groups[g];
    EXPECT_EQ(grp.find("values.fault.dip_deg"), nullptr);  // the key is one member, not a path
    EXPECT_EQ(grp.get("values")->get("fault.dip_deg")->number(), g == 0 ? 45 : 60);
    EXPECT_EQ(grp.get("n")->number(), 2);
    // the slip measure's section is written even where no slab is measured (a missing key would
    // read as NaN on both sides and pass below as "missing")
    EXPECT_TRUE(std::isfinite(member_metric(out / "members" / names[2 * g], "fault-4g/analysis/summary.json",
                                            "band_from_slip.levels_measured")));
    for (const auto& [name, src] : metrics) {
      const std::string file = src.substr(0, src.find(':')), key = src.substr(src.find(':') + 1);
      const double a = member_metric(out / "members" / names[2 * g], file, key);
      const double b = member_metric(out / "members" / names[2 * g + 1], file, key);
      const JsonValue* m = grp.get("metrics")->get(name);
      ASSERT_NE(m, nullptr) << name;
      if (!(std::isfinite(a) && std::isfinite(b))) {
        // a member where it was not measured (null, e.g. a near-surface dip not found on so
        // small a bed) is left out and counted as missing
        EXPECT_EQ(m->get("n")->number(), std::isfinite(a) + std::isfinite(b)) << name;
        EXPECT_EQ(m->get("missing")->number(), 2 - std::isfinite(a) - std::isfinite(b)) << name;
        continue;
      }
      const double mean = (a + b) / 2, sd = std::fabs(a - b) / std::sqrt(2.0);
      const double half = 12.7062047361747 * sd / std::sqrt(2.0);
      EXPECT_EQ(m->get("n")->number(), 2) << name;
      EXPECT_NEAR(m->get("mean")->number(), mean, 1e-12 * (1 + std::fabs(mean))) << name;
      EXPECT_NEAR(m->get("sd")->number(), sd, 1e-12 * (1 + sd)) << name;
      EXPECT_EQ(m->get("min")->number(), std::min(a, b)) << name;
      EXPECT_EQ(m->get("max")->number(), std::max(a, b)) << name;
      EXPECT_NEAR(m->get("ci95_low")->number(), mean - half, 1e-9 * (1 + std::fabs(half))) << name;
      EXPECT_NEAR(m->get("ci95_high")->number(), mean + half, 1e-9 * (1 + std::fabs(half))) << name;
    }
    // one g-level: no trend between g-levels to judge
    EXPECT_FALSE(grp.get("trends")->get("judged")->boolean());
    // K0 of this tiny bed is null in the consolidation summary (no circle 20 mm deep): left
    // out and counted
    const JsonValue* k0 = grp.get("metrics")->get("K0_last");
    ASSERT_NE(k0, nullptr);
    EXPECT_EQ(k0->get("n")->number(), 0);
    EXPECT_EQ(k0->get("missing")->number(), 2);
    EXPECT_TRUE(k0->get("mean")->is_null());
    EXPECT_TRUE(k0->get("ci95_low")->is_null());
    EXPECT_FALSE(k0->get("ci95_note")->string().empty());
  }
  // the CSV and the page, the figures
  const std::string csv = slurp(out / "sweep/summary.csv");
  EXPECT_EQ(csv.rfind("group,label,fault.dip_deg,members,members_done,n_band_width_4g_mm,", 0), 0u)
      << csv.substr(0, 200);
  EXPECT_NE(csv.find(",mean_band_width_4g_mm,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "sweep/report.html"));
  EXPECT_EQ(slurp(out / "sweep/trends.csv"),
            "group,statement,metric,extreme_g,other_g,n,mean_difference,ci95_low,ci95_high,order,"
            "statement_order\n");
  EXPECT_TRUE(fs::exists(out / "sweep/figures/band_width_vs_fault.dip_deg.svg"));
  EXPECT_TRUE(fs::exists(out / "sweep/figures/profiles_group0_4g.png"));

  // a rerun has nothing left to do; --status says so
  const CliRun again = run_scarp(t.path, "sweep '" + (t.path / "sweep.toml").string() + "'");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("4 of 4 members finished before"), std::string::npos) << again.err;
  const CliRun st = run_scarp(t.path, "sweep '" + (t.path / "sweep.toml").string() + "' --status");
  ASSERT_EQ(st.status, 0) << st.err;
  EXPECT_NE(st.out.find("members finished: 4/4"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("beds finished: 2/2"), std::string::npos) << st.out;
}

TEST(SweepCli, KilledSweepResumesToTheSameSummary) {
  TempDir t("sweep_kill");
  write(t.path / "tiny.toml", tiny_experiment());
  // faulted at 1 and 4 g: the trends between g-levels are judged on the two seeds
  write(t.path / "sweep.toml",
        "base = \"tiny.toml\"\nseeds = 2\n[vary]\n\"fault.g_levels\" = [[1, 4]]\n");
  const std::string sweep = (t.path / "sweep.toml").string();
  const CliRun ref = run_scarp(t.path, "sweep '" + sweep + "' --out '" + (t.path / "ref").string() + "' --jobs 2 --quiet");
  ASSERT_EQ(ref.status, 0) << ref.err;
  {  // the trends, by hand: the paired difference band(1 g) - band(4 g) over the two seeds
    const JsonValue j = read_json((t.path / "ref/sweep/summary.json").string());
    const JsonValue& tr = *j.get("groups")->items()[0].get("trends");
    EXPECT_TRUE(tr.get("judged")->boolean());
    const JsonValue* w = tr.get("widest_band_at_lowest_g");
    ASSERT_NE(w, nullptr);
    const JsonValue& d = w->get("band_width")->get("differences")->items().at(0);
    EXPECT_EQ(d.get("extreme_g")->number(), 1);
    EXPECT_EQ(d.get("other_g")->number(), 4);
    std::vector<double> diff;
    for (const char* seed : {"20100817", "20100818"}) {
      const fs::path m = t.path / "ref/members" / (std::string("g_levels=-1-4-_seed=") + seed);
      const double a = member_metric(m, "fault-1g/analysis/summary.json", "distortion_zone.mean_band_width_mm");
      const double b = member_metric(m, "fault-4g/analysis/summary.json", "distortion_zone.mean_band_width_mm");
      if (std::isfinite(a) && std::isfinite(b)) diff.push_back(a - b);
    }
    EXPECT_EQ(d.get("n")->number(), static_cast<double>(diff.size()));
    if (diff.size() == 2) {
      const double mean = (diff[0] + diff[1]) / 2;
      const double half = 12.7062047361747 * std::fabs(diff[0] - diff[1]) / std::sqrt(2.0) / std::sqrt(2.0);
      EXPECT_NEAR(d.get("mean")->number(), mean, 1e-12 * (1 + std::fabs(mean)));
      EXPECT_NEAR(d.get("ci95_low")->number(), mean - half, 1e-9 * (1 + half));
      const bool above = mean - half > 0, below = mean + half < 0;
      EXPECT_EQ(d.get("order")->string(), above ? "expected" : below ? "opposite" : "unresolved");
    } else {
      EXPECT_EQ(d.get("order")->string(), "not judged");
    }
    const std::string csv = slurp(t.path / "ref/sweep/trends.csv");
    EXPECT_NE(csv.find("\n0,widest_band_at_lowest_g,band_width,1,4,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\n0,steepest_slope_at_lowest_g,max_slope,1,4,"), std::string::npos) << csv;
  }

  // the same sweep killed (SIGKILL) once its first member has started, then run again
  const fs::path out = t.path / "killed";
  const std::string out_s = out.string(), log = (t.path / "killed.log").string();
  std::vector<std::string> args = {SCARP_BINARY, "sweep", sweep, "--out", out_s, "--jobs", "1",
                                   "--quiet", "--checkpoint-every", "0.2"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  const fs::path first = out / "members/g_levels=-1-4-_seed=20100817/member.log";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool killed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) break;  // finished before the kill point
    if (fs::exists(first)) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(killed) << "the sweep ended before its first member started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its runs got SIGTERM
  EXPECT_FALSE(fs::exists(out / "sweep/summary.json"));
  EXPECT_FALSE(fs::exists(out / "members/g_levels=-1-4-_seed=20100818/sweep.done"));
  const CliRun again = run_scarp(t.path, "sweep '" + sweep + "' --out '" + out_s + "' --jobs 1 --quiet");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(out / "sweep/summary.json"), slurp(t.path / "ref/sweep/summary.json"));
  EXPECT_EQ(slurp(out / "sweep/members.csv"), slurp(t.path / "ref/sweep/members.csv"));
}

TEST(SweepCli, FailingMemberIsReportedAndTheOthersFinish) {
  TempDir t("sweep_fail");
  write(t.path / "tiny.toml", tiny_experiment());
  // 5 settling steps cannot reach equilibrium: that member's bed (generate) fails
  write(t.path / "sweep.toml", "base = \"tiny.toml\"\nout = \"" + (t.path / "out").string() +
                                   "\"\n[vary]\n\"specimen.settle_max_steps\" = [400000, 5]\n");
  const CliRun r = run_scarp(t.path, "sweep '" + (t.path / "sweep.toml").string() + "' --jobs 2 --quiet");
  EXPECT_EQ(r.status, 3) << r.err;
  const fs::path good = t.path / "out/members/settle_max_steps=400000_seed=20100817";
  const fs::path bad = t.path / "out/members/settle_max_steps=5_seed=20100817";
  EXPECT_TRUE(fs::exists(good / "sweep.done"));
  EXPECT_TRUE(fs::exists(bad / "sweep.failed"));
  EXPECT_FALSE(fs::exists(bad / "sweep.done"));
  // reported: the log's path and its last lines (the stage's own error), then one line at the end
  EXPECT_NE(r.err.find("failed (exit 3); log "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bed.log"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("| scarp: run stopped: generate: settling"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scarp: run stopped: 1 of 2 members failed"), std::string::npos) << r.err;
  // the summary has the finished member and names the failed one
  const JsonValue s = read_json((t.path / "out/sweep/summary.json").string());
  EXPECT_EQ(s.get("members_done")->number(), 1);
  ASSERT_EQ(s.get("members_failed")->items().size(), 1u);
  EXPECT_EQ(s.get("members_failed")->items()[0].string(), bad.filename().string());
  EXPECT_EQ(s.get("groups")->items()[0].get("metrics")->get("band_width_4g_mm")->get("n")->number(), 1);
  EXPECT_TRUE(s.get("groups")->items()[0].get("metrics")->get("band_width_4g_mm")->get("ci95_low")->is_null());
}
