// The sweep file (config/sweep.h): expansion order and seeds, zipped lists, and every bad file
// refused in one line naming the file and the key, before anything runs; the two examples load.
#include <gtest/gtest.h>

#include "config/experiment_toml.h"
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/sweep.h"
#include "engine/errors.h"

using namespace scarp;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path path = fs::temp_directory_path() / ("scarp_sweep_file_" + std::to_string(::getpid()));
  Dir() {
    fs::create_directories(path);
    std::ofstream(path / "base.toml") << "name = \"b\"\n[specimen]\nseed = 7\n[fault]\ng_levels = [80]\n"
                                   "snapshot_throws_m = []\nprofile_every_m = 0.001\n";
  }
  ~Dir() { fs::remove_all(path); }
  std::string file(const std::string& text) const {
    const fs::path p = path / "sweep.toml";
    std::ofstream(p) << text;
    return p.string();
  }
};

// The one-line message of a refused sweep file.
std::string refused(const Dir& d, const std::string& text) {
  const std::string f = d.file(text);
  try {
    load_sweep(f);
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(f, 0), 0u) << "names the file: " << m;
    return m;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

}  // namespace

TEST(SweepFile, GridOrderSeedsAndGroups) {
  Dir d;
  const SweepConfig s = load_sweep(d.file("base = \"base.toml\"\nseeds = 2\nout = \"o\"\n[vary]\n"
                                          "\"fault.dip_deg\" = [45, 60]\nfault.sense = [\"reverse\", \"normal\"]\n"));
  ASSERT_EQ(s.members.size(), 8u);
  ASSERT_EQ(s.groups.size(), 4u);
  EXPECT_EQ(s.out_dir, fs::absolute("o").lexically_normal().string());
  // the first axis slowest, the seeds fastest; count 2 = the base seed and the next
  EXPECT_EQ(s.members[0].config.fault.dip_deg, 45);
  EXPECT_EQ(s.members[0].config.fault.sense, "reverse");
  EXPECT_EQ(s.members[0].seed, 7u);
  EXPECT_EQ(s.members[1].seed, 8u);
  EXPECT_EQ(s.members[1].config.specimen.seed, 8u);
  EXPECT_EQ(s.members[2].config.fault.sense, "normal");
  EXPECT_EQ(s.members[4].config.fault.dip_deg, 60);
  EXPECT_EQ(s.groups[1].label, "fault.dip_deg = 45, fault.sense = \"normal\"");
  EXPECT_EQ(s.groups[1].members, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(s.members[3].name, "dip_deg=45_sense=-normal-_seed=8");
  EXPECT_EQ(s.members[3].config.output.dir, s.out_dir + "/members/" + s.members[3].name);
  EXPECT_EQ(s.members[7].config.fault.g_levels, (std::vector<double>{80}));  // the base's
}

TEST(SweepFile, ZipAndSeedListAndListValues) {
  Dir d;
  const SweepConfig s = load_sweep(
      d.file("base = \"base.toml\"\ncombine = \"zip\"\nseeds = [3, 11]\n[vary]\n"
             "\"fault.dip_deg\" = [45, 60, 75]\n\"fault.throw_m\" = [0.01, 0.02, 0.03]\n"
             "\"fault.g_levels\" = [[1, 40], [80], [40, 80]]\n"));
  ASSERT_EQ(s.members.size(), 6u);
  EXPECT_EQ(s.members[2].config.fault.dip_deg, 60);
  EXPECT_EQ(s.members[2].config.fault.throw_m, 0.02);
  EXPECT_EQ(s.members[2].config.fault.g_levels, (std::vector<double>{80}));
  EXPECT_EQ(s.members[4].config.fault.g_levels, (std::vector<double>{40, 80}));
  EXPECT_EQ(s.members[5].seed, 11u);
}

TEST(SweepFile, BadFilesAreRefusedInOneLineNamingTheKey) {
  Dir d;
  const std::string b = "base = \"base.toml\"\n";
  std::string m = refused(d, b + "[vary]\n\"fault.dip_degs\" = [45]\n");
  EXPECT_NE(m.find("unknown experiment key 'fault.dip_degs'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'fault.dip_deg'?"), std::string::npos) << m;
  m = refused(d, b + "[vary]\nfalt.dip_deg = [45]\n");
  EXPECT_NE(m.find("did you mean 'fault.dip_deg'?"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.dip_deg\" = []\n");
  EXPECT_NE(m.find("'fault.dip_deg' is an empty list"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.dip_deg\" = 45\n");
  EXPECT_NE(m.find("must be a list"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.dip_deg\" = [45, 95]\n");
  EXPECT_NE(m.find(":3:24: 'fault.dip_deg' = 95 is out of range"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.dip_deg\" = [45, \"steep\"]\n");
  EXPECT_NE(m.find("'fault.dip_deg' must be a number"), std::string::npos) << m;
  // valid alone, invalid together: the member is named
  m = refused(d, b + "[vary]\n\"fault.throw_m\" = [0.002]\n\"fault.profile_every_m\" = [0.003]\n");
  EXPECT_NE(m.find("member 0 (fault.throw_m = 0.002, fault.profile_every_m = 0.003"), std::string::npos) << m;
  EXPECT_NE(m.find("'fault.profile_every_m'"), std::string::npos) << m;
  // one axis: a value that breaks the base is refused at its own position
  m = refused(d, b + "[vary]\n\"fault.throw_m\" = [0.05, 0.0005]\n");
  EXPECT_NE(m.find(":3:26:"), std::string::npos) << m;
  EXPECT_NE(m.find("(with 'fault.throw_m' = 0.0005 on the base experiment"), std::string::npos) << m;
  // several axes: a value of the wrong type, or out of its range, is still named at its place
  m = refused(d, b + "[vary]\n\"fault.throw_m\" = [0.05]\n\"fault.dip_deg\" = [45, \"steep\"]\n");
  EXPECT_NE(m.find(":4:24:"), std::string::npos) << m;
  EXPECT_NE(m.find("'fault.dip_deg' must be a number"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.throw_m\" = [0.05]\n\"fault.dip_deg\" = [45, 95]\n");
  EXPECT_NE(m.find(":4:24: member 1 (fault.throw_m = 0.05, fault.dip_deg = 95"), std::string::npos) << m;
  EXPECT_NE(m.find("'fault.dip_deg' = 95 is out of range"), std::string::npos) << m;
  // invalid alone, valid together: several axes are checked member by member only
  const SweepConfig together = load_sweep(d.file(
      b + "combine = \"zip\"\n[vary]\n\"fault.throw_m\" = [0.0005, 0.05]\n"
          "\"fault.profile_every_m\" = [0.0005, 0.001]\n"));
  ASSERT_EQ(together.members.size(), 2u);
  EXPECT_EQ(together.members[0].config.fault.throw_m, 0.0005);
  EXPECT_EQ(together.members[0].config.fault.profile_every_m, 0.0005);
  m = refused(d, b + "[vary]\n\"fault.throw_m\" = [0.0005, 0.05]\n"
                     "\"fault.profile_every_m\" = [0.0005, 0.001]\n");  // the grid pairs 0.0005 with 0.001
  EXPECT_NE(m.find("member 1 (fault.throw_m = 0.0005, fault.profile_every_m = 0.001"), std::string::npos) << m;
  m = refused(d, b + "combine = \"zip\"\n[vary]\n\"fault.dip_deg\" = [45, 60]\n\"fault.throw_m\" = [0.01]\n");
  EXPECT_NE(m.find("'fault.throw_m' has 1 values, 'fault.dip_deg' has 2"), std::string::npos) << m;
  m = refused(d, b + "max_members = 5\nseeds = 2\n[vary]\n\"fault.dip_deg\" = [30, 45, 60]\n");
  EXPECT_NE(m.find("more than 'max_members' = 5"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"specimen.seed\" = [1, 2]\n");
  EXPECT_NE(m.find("'specimen.seed' cannot be varied"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"output.dir\" = [\"x\"]\n");
  EXPECT_NE(m.find("'output.dir' cannot be varied"), std::string::npos) << m;
  m = refused(d, b + "[vary]\n\"fault.dip_deg\" = [45, 45]\n");
  EXPECT_NE(m.find("lists 45 twice"), std::string::npos) << m;
  m = refused(d, b + "sedes = 3\n");
  EXPECT_NE(m.find("unknown sweep key 'sedes'"), std::string::npos) << m;
  m = refused(d, b + "seeds = 0\n");
  EXPECT_NE(m.find("'seeds' = 0"), std::string::npos) << m;
  m = refused(d, b + "seeds = [1, 1]\n");
  EXPECT_NE(m.find("'seeds' lists 1 twice"), std::string::npos) << m;
  m = refused(d, b + "combine = \"cross\"\n");
  EXPECT_NE(m.find("'combine' must be"), std::string::npos) << m;
  m = refused(d, "base = \"missing.toml\"\n");
  EXPECT_NE(m.find("'base' = 'missing.toml': no such file"), std::string::npos) << m;
  m = refused(d, "seeds = 2\n");
  EXPECT_NE(m.find("'base' is missing"), std::string::npos) << m;
  m = refused(d, b + "[vary\n");
  EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
}

TEST(SweepFile, TheExamplesLoadAndExpand) {
  // relative to the examples' folder (the base), so load from the source tree
  const fs::path ex = fs::path(SCARP_SOURCE_DIR) / "examples";
  const SweepConfig seeds = load_sweep((ex / "seeds.toml").string(), "/tmp/unused");
  ASSERT_EQ(seeds.members.size(), 5u);
  ASSERT_EQ(seeds.groups.size(), 1u);
  for (const SweepMember& m : seeds.members)
    EXPECT_EQ(m.config.fault.g_levels, (std::vector<double>{1, 40, 80}));
  EXPECT_EQ(seeds.members[4].seed, seeds.base.specimen.seed + 4);
  // default.toml's reduced bed
  const ExperimentConfig def = load_experiment((ex / "default.toml").string());
  EXPECT_EQ(seeds.base.specimen.disks_per_layer, def.specimen.disks_per_layer);
  EXPECT_EQ(seeds.base.specimen.radii_m, def.specimen.radii_m);
  // the fidelity study's sweeps: the full bed, five seeds; the speed factor shares their beds
  const ExperimentConfig full = load_experiment((ex / "full-study.toml").string());
  const SweepConfig base = load_sweep((ex / "fidelity/baseline.toml").string(), "/tmp/unused");
  const SweepConfig speed = load_sweep((ex / "fidelity/speed.toml").string(), "/tmp/unused");
  ASSERT_EQ(base.members.size(), 5u);
  ASSERT_EQ(speed.members.size(), 5u);
  EXPECT_EQ(base.base.specimen.disks_per_layer, full.specimen.disks_per_layer);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(base.members[k].seed, full.specimen.seed + k);
    EXPECT_EQ(speed.members[k].seed, base.members[k].seed);
    EXPECT_EQ(base.members[k].config.fault.g_levels, (std::vector<double>{1, 40, 80}));
    EXPECT_EQ(speed.members[k].config.fault.g_levels, (std::vector<double>{1}));
    EXPECT_EQ(speed.members[k].config.fault.speed_m_s, 0.065);
    EXPECT_EQ(stage_fingerprint(speed.members[k].config, Stage::Consolidate),
              stage_fingerprint(base.members[k].config, Stage::Consolidate));
  }
  // factors 1 and 6 are fault-stage settings: the baseline's beds, the baseline's 1 g run at
  // kappa's own g-level
  const SweepConfig kappa = load_sweep((ex / "fidelity/kappa.toml").string(), "/tmp/unused");
  const SweepConfig damping = load_sweep((ex / "fidelity/damping.toml").string(), "/tmp/unused");
  ASSERT_EQ(kappa.members.size(), 5u);
  ASSERT_EQ(damping.members.size(), 3u);
  // each member on the baseline's bed of its seed
  auto shares_the_baselines_bed = [&](const SweepMember& m, std::size_t k) {
    EXPECT_EQ(m.seed, base.members[k].seed);
    EXPECT_EQ(stage_fingerprint(m.config, Stage::Consolidate),
              stage_fingerprint(base.members[k].config, Stage::Consolidate));
  };
  for (std::size_t k = 0; k < kappa.members.size(); ++k) {
    shares_the_baselines_bed(kappa.members[k], k);
    EXPECT_EQ(kappa.members[k].config.fault.kappa_as_at_g, 1.0);
    EXPECT_EQ(kappa.members[k].config.fault.g_levels, (std::vector<double>{80}));
  }
  for (std::size_t k = 0; k < damping.members.size(); ++k) {
    shares_the_baselines_bed(damping.members[k], k);
    EXPECT_EQ(damping.members[k].config.fault.local_damping, 0.2);
    EXPECT_EQ(damping.members[k].config.fault.g_levels, (std::vector<double>{1, 80}));
  }
  // factor 2 (the container's friction) too; factor 3 (the deposition) needs beds of its own
  const SweepConfig walls = load_sweep((ex / "fidelity/walls.toml").string(), "/tmp/unused");
  const SweepConfig deposition = load_sweep((ex / "fidelity/deposition.toml").string(), "/tmp/unused");
  const SweepConfig footwall = load_sweep((ex / "fidelity/footwall.toml").string(), "/tmp/unused");
  ASSERT_EQ(footwall.members.size(), 3u);
  ASSERT_EQ(walls.members.size(), 3u);
  ASSERT_EQ(deposition.members.size(), 5u);
  for (std::size_t k = 0; k < walls.members.size(); ++k) {
    shares_the_baselines_bed(walls.members[k], k);
    EXPECT_EQ(walls.members[k].config.fault.wall_friction, 0.73);
    EXPECT_EQ(walls.members[k].config.fault.g_levels, (std::vector<double>{1, 80}));
    const ExperimentConfig& d = deposition.members[k].config;
    EXPECT_EQ(deposition.members[k].seed, base.members[k].seed);
    EXPECT_EQ(d.specimen.deposition_friction, 0.73);
    EXPECT_EQ(d.contact.friction, full.contact.friction);  // restored after trimming
    EXPECT_NE(stage_fingerprint(d, Stage::Generate), stage_fingerprint(base.members[k].config, Stage::Generate));
    // the longer footwall: the pour widened with the box, the same disks per metre
    const SpecimenConfig& fw = footwall.members[k].config.specimen;
    const SpecimenConfig& bs = base.members[k].config.specimen;
    EXPECT_EQ(footwall.members[k].seed, base.members[k].seed);
    EXPECT_EQ(fw.box_right_m, 1.05);
    EXPECT_NEAR(fw.disks_per_layer / (fw.box_right_m - fw.box_left_m),
                bs.disks_per_layer / (bs.box_right_m - bs.box_left_m), 0.5);
    EXPECT_EQ(footwall.members[k].config.fault.scan_x_max_m, full.fault.scan_x_max_m);
  }
  const SweepConfig dip = load_sweep((ex / "sweep-dip.toml").string(), "/tmp/unused");
  ASSERT_EQ(dip.members.size(), 9u);
  ASSERT_EQ(dip.groups.size(), 3u);
  EXPECT_EQ(dip.members[0].config.fault.dip_deg, 45);
  EXPECT_EQ(dip.members[8].config.fault.dip_deg, 75);
  EXPECT_EQ(dip.members[8].config.fault.g_levels, (std::vector<double>{80}));
}

// Factor 7's disk-size series (docs/fidelity.md): each sweep scales every radius by one factor,
// with the disks per layer, the depth floor and the marker thickness following, and changes
// nothing else (with those keys put back, every stage's fingerprint is the baseline's), so a
// typo in one file would make it another experiment.
TEST(SweepFile, TheDiskSizeSeriesScalesTheDisksAndNothingElse) {
  const fs::path ex = fs::path(SCARP_SOURCE_DIR) / "examples";
  const SweepConfig base = load_sweep((ex / "fidelity/baseline.toml").string(), "/tmp/unused");
  const SpecimenConfig& b = base.base.specimen;
  const struct { const char* file; double scale; std::size_t seeds; } series[] = {
      {"fidelity/disks-0.5x.toml", 0.5, 3}, {"fidelity/disks-0.71x.toml", 1.0 / std::sqrt(2.0), 3},
      {"fidelity/disks-1.4x.toml", std::sqrt(2.0), 5}, {"fidelity/disks-2x.toml", 2.0, 5}};
  for (const auto& e : series) {
    SCOPED_TRACE(e.file);
    const SweepConfig s = load_sweep((ex / e.file).string(), "/tmp/unused");
    ASSERT_EQ(s.members.size(), e.seeds);
    for (std::size_t k = 0; k < s.members.size(); ++k) {
      const ExperimentConfig& c = s.members[k].config;
      const SpecimenConfig& p = c.specimen;
      EXPECT_EQ(s.members[k].seed, base.members[k].seed);  // paired with the baseline's beds
      ASSERT_EQ(p.radii_m.size(), b.radii_m.size());
      for (std::size_t r = 0; r < p.radii_m.size(); ++r)  // every size (the files round to 0.1 %)
        EXPECT_NEAR(p.radii_m[r] / b.radii_m[r], e.scale, 2e-3 * e.scale) << "radius " << r;
      // the same solid area per layer (the count goes as 1 / scale^2), to the nearest disk
      EXPECT_NEAR(static_cast<double>(p.disks_per_layer), b.disks_per_layer / (e.scale * e.scale), 0.5 + 1e-9);
      // the Eq. 13 depth floor is D50 (the largest disks, three quarters of the count), to 0.1 %
      EXPECT_NEAR(c.contact.depth_floor_m, 2.0 * p.radii_m[0], 2e-3 * p.radii_m[0]);
      // a marker layer one to one and a half of the largest disks thick (not scaled: 1.34 D
      // for the baseline, 0.71x and 0.5x, about 1 D for 1.41x and 2x)
      EXPECT_GE(p.marker_thickness_m, 2.0 * p.radii_m[0] * 0.999);
      EXPECT_LE(p.marker_thickness_m, 3.0 * p.radii_m[0] * 1.01);
      EXPECT_EQ(c.fault.g_levels, (std::vector<double>{1, 80}));
      // nothing else differs from the baseline's member of the same seed
      ExperimentConfig back = c;
      const ExperimentConfig& bm = base.members[k].config;
      back.specimen.radii_m = bm.specimen.radii_m;
      back.specimen.disks_per_layer = bm.specimen.disks_per_layer;
      back.specimen.marker_thickness_m = bm.specimen.marker_thickness_m;
      back.contact.depth_floor_m = bm.contact.depth_floor_m;
      back.fault.g_levels = bm.fault.g_levels;
      for (const Stage st : {Stage::Generate, Stage::Consolidate, Stage::Fault})
        EXPECT_EQ(stage_fingerprint(back, st), stage_fingerprint(bm, st)) << "stage " << static_cast<int>(st);
    }
  }
  // factor 1 on the series: kappa held at 80 g on the 1.41x and 2x disks' own beds
  for (const char* size : {"1.4x", "2x"}) {
    SCOPED_TRACE(size);
    const SweepConfig disks = load_sweep((ex / (std::string("fidelity/disks-") + size + ".toml")).string(), "/tmp/unused");
    const SweepConfig kappa = load_sweep((ex / (std::string("fidelity/kappa-") + size + ".toml")).string(), "/tmp/unused");
    ASSERT_EQ(kappa.members.size(), disks.members.size());
    for (std::size_t k = 0; k < kappa.members.size(); ++k) {
      EXPECT_EQ(kappa.members[k].seed, disks.members[k].seed);
      EXPECT_EQ(stage_fingerprint(kappa.members[k].config, Stage::Consolidate),
                stage_fingerprint(disks.members[k].config, Stage::Consolidate));
      EXPECT_EQ(kappa.members[k].config.fault.kappa_as_at_g, 1.0);
      EXPECT_EQ(kappa.members[k].config.fault.g_levels, (std::vector<double>{80}));
    }
  }
}

TEST(SweepFile, ValuesAreNamedInTheirShortestExactForm) {
  Dir d;
  const SweepConfig s = load_sweep(
      d.file("base = \"base.toml\"\n[vary]\n\"contact.friction\" = [0.73, 1.0, 2e-5]\n"
             "\"specimen.radii_m\" = [[2.1e-3, 1.05e-3, 0.74e-3]]\n"));
  ASSERT_EQ(s.members.size(), 3u);
  EXPECT_EQ(s.members[0].values[0], "0.73");  // toml++ alone writes 0.72999999999999998
  EXPECT_EQ(s.members[1].values[0], "1.0");   // still a float
  EXPECT_EQ(s.members[2].values[0], "2e-05");
  EXPECT_EQ(s.members[0].values[1], "[0.0021, 0.00105, 0.00074]");
  EXPECT_EQ(s.members[0].config.contact.friction, 0.73);  // read back to the same double
  EXPECT_EQ(s.members[2].config.contact.friction, 2e-5);
  EXPECT_EQ(s.members[0].config.specimen.radii_m, (std::vector<double>{2.1e-3, 1.05e-3, 0.74e-3}));
  EXPECT_EQ(s.members[0].name.rfind("friction=0.73_radii_m=-0.0021-0.00105-0.00074-_seed=7", 0), 0u)
      << s.members[0].name;
  EXPECT_NE(s.groups[0].label.find("contact.friction = 0.73"), std::string::npos) << s.groups[0].label;
}
