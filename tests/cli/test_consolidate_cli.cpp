// scarp consolidate and scarp calibrate through the real binary (SCARP_BINARY): a missing bed
// is one line and exit status 2; on the small cached bed both commands finish, print their
// tables and write their summaries.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "experiment/consolidate_bed.h"
#include "support/cli_run.h"
#include "support/test_files.h"

namespace fs = std::filesystem;

namespace {

using scarp::test::CliRun;
using scarp::test::slurp;

CliRun run(const fs::path& dir, const std::string& args) { return scarp::test::run_scarp(dir, args); }

// The small bed's experiment (tests/experiment/consolidate_bed.h small_config) as a file.
std::string small_toml(const fs::path& out_dir, const std::string& extra = "") {
  return "name = \"small\"\nthreads = 1\n"
         "[specimen]\nbox_left_m = -0.03\nbox_right_m = 0.03\nheight_m = 0.04\nlayers = 6\n"
         "disks_per_layer = 95\nmarker_spacing_m = 0.01\nmarker_thickness_m = 0.002\n"
         "[consolidation]\ng_levels = [1, 20, 40]\nmeasure_radius_m = 0.006\n"
         "profile_points = 7\nprofile_columns = 1\n" +
         extra + "[fault]\ng_levels = [40]\nscan_x_min_m = -0.03\nscan_x_max_m = 0.03\n" +
         "[output]\nvtk = false\nfigures = false\ndir = \"" + out_dir.string() + "\"\n";
}

}  // namespace

TEST(ConsolidateCli, MissingBedIsOneLine) {
  scarp::consol_test::TempDir t("consolidate_cli_missing");
  const fs::path exp = t.path / "exp.toml";
  std::ofstream(exp) << small_toml(t.path / "out");
  for (const char* cmd : {"consolidate", "calibrate"}) {
    const CliRun r = run(t.path, std::string(cmd) + " --quiet '" + exp.string() + "'");
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("specimen.scarp"), std::string::npos) << r.err;
  }
}

TEST(ConsolidateCli, ConsolidateAndCalibrateTheSmallBed) {
  const std::string bed = scarp::consol_test::small_bed();
  scarp::consol_test::TempDir t("consolidate_cli_run");
  const fs::path exp = t.path / "exp.toml";
  std::ofstream(exp) << small_toml(t.path / "out",
                                   "[calibration]\nkn0_grid_N_m = [0.5e7]\nm_grid = [0.4]\n");
  CliRun r = run(t.path, "consolidate --quiet '" + exp.string() + "' --specimen '" + bed + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("settlement vs Eq. 2"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(t.path / "out/consolidate/summary.json"));
  EXPECT_TRUE(fs::exists(t.path / "out/consolidate/specimen_40g.scarp"));
  r = run(t.path, "calibrate --quiet '" + exp.string() + "' --specimen '" + bed + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Eq. 8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<- best"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(t.path / "out/calibrate/summary.json"));
  EXPECT_TRUE(fs::exists(t.path / "out/calibrate/pairs/kn0_5MN_m_0.4/pair_result.csv"));
}
