// The output-folder guard: one experiment per folder, resume in place, clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/errors.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/output_dir.h"

using namespace scarp;
namespace fs = std::filesystem;

namespace {
fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("scarp_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

TEST(OutputDir, FreshThenResume) {
  const fs::path d = fresh("outdir_resume");
  EXPECT_EQ(prepare_output_dir(d.string(), "name = \"a\"\n", "00000000000000aa", false),
            OutputDirMode::fresh);
  EXPECT_EQ(read_file((d / "experiment.toml").string()), "name = \"a\"\n");
  EXPECT_EQ(read_output_fingerprint(d.string()), "00000000000000aa");
  save_checkpoint(d.string(), "fault", "fault", "progress");
  // the same experiment (another name, same physics): resume in place, checkpoints kept
  EXPECT_EQ(prepare_output_dir(d.string(), "name = \"b\"\n", "00000000000000aa", false),
            OutputDirMode::resume);
  EXPECT_EQ(read_file((d / "experiment.toml").string()), "name = \"b\"\n");
  EXPECT_TRUE(fs::exists(checkpoint_path(d.string(), "fault")));
  fs::remove_all(d);
}

TEST(OutputDir, AnotherExperimentIsRefused) {
  const fs::path d = fresh("outdir_other");
  prepare_output_dir(d.string(), "a\n", "00000000000000aa", false);
  save_checkpoint(d.string(), "fault", "fault", "progress");
  try {
    prepare_output_dir(d.string(), "b\n", "00000000000000bb", false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              d.string() + " holds the results of another experiment (fingerprint "
                           "00000000000000aa, this experiment's is 00000000000000bb; see " +
                  (d / "experiment.toml").string() +
                  "); choose another output.dir, or force to overwrite them");
  }
  EXPECT_EQ(read_file((d / "experiment.toml").string()), "a\n");  // untouched
  EXPECT_EQ(prepare_output_dir(d.string(), "b\n", "00000000000000bb", true), OutputDirMode::replaced);
  EXPECT_EQ(read_output_fingerprint(d.string()), "00000000000000bb");
  EXPECT_FALSE(fs::exists(checkpoint_path(d.string(), "fault")));  // not resumed by the new one
  fs::remove_all(d);
}

TEST(OutputDir, NonEmptyFolderWithoutFingerprintIsRefused) {
  const fs::path d = fresh("outdir_foreign");
  fs::create_directories(d);
  std::ofstream(d / "thesis.tex") << "precious";
  try {
    prepare_output_dir(d.string(), "a\n", "00000000000000aa", false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not empty and holds no scarp results"), std::string::npos);
  }
  EXPECT_EQ(prepare_output_dir(d.string(), "a\n", "00000000000000aa", true), OutputDirMode::replaced);
  EXPECT_EQ(read_file((d / "thesis.tex").string()), "precious");
  fs::remove_all(d);
}

TEST(OutputDir, UnwritableFolderIsOneLine) {
  const fs::path d = fresh("outdir_unwritable");
  fs::create_directories(d);
  std::ofstream(d / "file") << "x";
  try {  // a parent that is a file: cannot be created (as root too)
    prepare_output_dir((d / "file" / "sub").string(), "a\n", "aa", false);
    FAIL();
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("cannot create the output folder " + (d / "file" / "sub").string() + ": ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  try {
    prepare_output_dir((d / "file").string(), "a\n", "aa", false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exists and is not a folder"), std::string::npos);
  }
  // a folder whose files cannot be written: experiment.toml taken by a folder
  const fs::path w = d / "out";
  fs::create_directories(w / "experiment.toml" / "x");
  std::ofstream(w / "fingerprint") << "aa\n";
  try {
    prepare_output_dir(w.string(), "a\n", "aa", false);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot write " + (w / "experiment.toml").string() + ": ", 0), 0u)
        << e.what();
  }
  if (::geteuid() != 0) {
    const fs::path ro = d / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(prepare_output_dir(ro.string(), "a\n", "aa", false), RunError);
    fs::permissions(ro, fs::perms::owner_all);
  }
  fs::remove_all(d);
}
