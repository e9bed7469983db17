// The run folder's names (experiment/layout.h): labels, paths, and the discovery of fault
// runs that analysis does by reading folder names back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiment/layout.h"

using namespace scarp;
namespace fs = std::filesystem;

TEST(Layout, Labels) {
  EXPECT_EQ(layout::g_label(80), "80");
  EXPECT_EQ(layout::g_label(2.5), "2.5");
  EXPECT_EQ(layout::g_label(1), "1");
  EXPECT_EQ(layout::throw_label(0.010), "10mm");
  EXPECT_EQ(layout::throw_label(0.0025), "2.5mm");
  EXPECT_EQ(layout::throw_label(0.0), "0mm");
  EXPECT_EQ(layout::throw_label(-1e-9), "0mm");
  EXPECT_EQ(layout::throw_label(0.0123456), "12.346mm");
  EXPECT_EQ(layout::fault_dir_name(80), "fault-80g");
  EXPECT_EQ(layout::fault_dir_name(40, "fast"), "fault-40g-fast");
  EXPECT_EQ(layout::consolidated_specimen("r", 80), "r/consolidate/specimen_80g.scarp");
  EXPECT_EQ(layout::generated_specimen("r"), "r/generate/specimen.scarp");
  EXPECT_EQ(layout::markers_name(0.005), "markers_5mm.csv");
  EXPECT_EQ(layout::particles_stem(0.05), "particles_50mm");
}

TEST(Layout, FaultFolderNamesReadBackExactly) {
  for (const double g : {1.0, 2.5, 40.0, 80.0, 0.125})
    for (const std::string tag : {"", "fast", "v2-b"}) {
      const auto p = layout::parse_fault_dir_name(layout::fault_dir_name(g, tag));
      ASSERT_TRUE(p.has_value()) << g << " " << tag;
      EXPECT_EQ(p->g_level, g);
      EXPECT_EQ(p->tag, tag);
    }
  for (const char* bad : {"fault-", "fault-g", "fault-80", "fault-80gx", "fault-80g-", "fault-080g",
                          "fault-8e1g", "faults-80g", "consolidate", "fault- 80g"})
    EXPECT_FALSE(layout::parse_fault_dir_name(bad).has_value()) << bad;
}

TEST(Layout, FaultRunDirsAreFoundAndOrdered) {
  const fs::path root = fs::temp_directory_path() / "scarp-test-layout";
  fs::remove_all(root);
  for (const char* d : {"fault-80g", "fault-1g", "fault-40g-fast", "fault-40g", "generate", "fault-x"})
    fs::create_directories(root / d);
  std::ofstream(root / "fault-2g") << "a file, not a run";
  const std::vector<layout::FaultRunDir> runs = layout::fault_run_dirs(root.string());
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].g_level, 1.0);
  EXPECT_EQ(runs[1].g_level, 40.0);
  EXPECT_EQ(runs[1].tag, "");
  EXPECT_EQ(runs[2].tag, "fast");
  EXPECT_EQ(runs[3].g_level, 80.0);
  EXPECT_EQ(runs[3].path, (root / "fault-80g").string());
  fs::remove_all(root);
}
