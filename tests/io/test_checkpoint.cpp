// Checkpoints: round trip, every truncation, bit flips, version and kind mismatch, fallback to
// the previous file, failed writes leave the previous file intact.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/world.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "support/test_files.h"

using namespace scarp;
namespace fs = std::filesystem;

namespace {

using test::TempDir;

std::string decode_error(std::string_view bytes, std::string_view kind = "fault") {
  try {
    decode_checkpoint(bytes, kind, "f.ckpt");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

void write_raw(const std::string& p, const std::string& data) {
  std::ofstream(p, std::ios::binary) << data;
}

struct Collect {
  std::vector<std::string> lines;
  WarningSink sink() {
    return [this](const std::string& s) { lines.push_back(s); };
  }
};

}  // namespace

TEST(Checkpoint, RoundTripInMemory) {
  std::string payload;
  for (int i = 0; i < 1000; ++i) payload.push_back(static_cast<char>(i * 7));
  const std::string bytes = encode_checkpoint("fault", payload);
  EXPECT_EQ(bytes.substr(0, 8), "SCARPCKP");
  EXPECT_EQ(bytes.size(), 8 + 4 + 4 + 5 + 8 + payload.size() + 4);
  EXPECT_EQ(decode_checkpoint(bytes, "fault"), payload);
  EXPECT_EQ(decode_checkpoint(encode_checkpoint("k", ""), "k"), "");
  EXPECT_THROW(encode_checkpoint("", "x"), std::invalid_argument);
}

TEST(Checkpoint, EveryTruncationIsRefused) {
  const std::string bytes = encode_checkpoint("fault", "a small payload");
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string e = decode_error(std::string_view(bytes).substr(0, n));
    EXPECT_NE(e.find("truncated"), std::string::npos) << "cut at " << n << ": " << e;
    EXPECT_EQ(e.rfind("f.ckpt: ", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
  }
}

TEST(Checkpoint, EveryBitFlipIsRefused) {
  const std::string bytes = encode_checkpoint("fault", "payload bytes 0123456789");
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string b = bytes;
      b[i] = static_cast<char>(b[i] ^ (1 << bit));
      EXPECT_NE(decode_error(b), "") << "flip byte " << i << " bit " << bit;
    }
  std::string b = bytes;
  b[30] = static_cast<char>(b[30] ^ 4);  // inside the payload
  EXPECT_NE(decode_error(b).find("corrupt checkpoint (CRC-32 mismatch: stored "), std::string::npos)
      << decode_error(b);
  EXPECT_NE(decode_error(bytes + "x").find("1 unexpected bytes after the payload"), std::string::npos);
  EXPECT_EQ(decode_error("GARBAGE!xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"),
            "f.ckpt: not a scarp checkpoint (no SCARPCKP signature)");
}

TEST(Checkpoint, VersionMismatchIsRefused) {
  const std::string e = decode_error(encode_checkpoint("fault", "x", kCheckpointVersion + 1));
  EXPECT_EQ(e, "f.ckpt: checkpoint format version " + std::to_string(kCheckpointVersion + 1) +
                   ", this scarp reads " + std::to_string(kCheckpointVersion) +
                   " (written by another scarp version; the stage restarts without it)");
}

TEST(Checkpoint, WrongKindIsRefused) {
  EXPECT_EQ(decode_error(encode_checkpoint("consolidation", "x"), "fault"),
            "f.ckpt: holds a 'consolidation' checkpoint, expected 'fault'");
}

TEST(Checkpoint, SaveLoadRotate) {
  TempDir d("ckpt_rotate");
  Collect w;
  EXPECT_FALSE(load_checkpoint(d.str(), "s", "fault", w.sink()).has_value());
  EXPECT_TRUE(w.lines.empty());
  save_checkpoint(d.str(), "s", "fault", "one");
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "one");
  EXPECT_FALSE(fs::exists(previous_checkpoint_path(d.str(), "s")));
  save_checkpoint(d.str(), "s", "fault", "two");
  save_checkpoint(d.str(), "s", "fault", "three");
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "three");
  EXPECT_EQ(decode_checkpoint(read_file(previous_checkpoint_path(d.str(), "s")), "fault"), "two");
  EXPECT_TRUE(w.lines.empty());
  // no temporary files left behind
  int files = 0;
  for (const auto& e : fs::directory_iterator(d.path)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 2);
  // a save into a folder that does not exist yet creates it
  save_checkpoint(d.str() + "/sub/dir", "s", "fault", "deep");
  EXPECT_EQ(*load_checkpoint(d.str() + "/sub/dir", "s", "fault", w.sink()), "deep");
}

TEST(Checkpoint, FallsBackToThePreviousOne) {
  TempDir d("ckpt_fallback");
  save_checkpoint(d.str(), "s", "fault", "older");
  save_checkpoint(d.str(), "s", "fault", "newer");
  const std::string cur = checkpoint_path(d.str(), "s");
  const std::string good = read_file(cur);

  write_raw(cur, good.substr(0, good.size() - 3));  // truncated
  Collect w;
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "older");
  ASSERT_EQ(w.lines.size(), 2u);
  EXPECT_EQ(w.lines[0].rfind(cur + ": truncated checkpoint", 0), 0u) << w.lines[0];
  EXPECT_NE(w.lines[0].find("; checkpoint ignored"), std::string::npos);
  EXPECT_EQ(w.lines[1], "resuming from the previous checkpoint " + previous_checkpoint_path(d.str(), "s"));

  std::string bad = good;  // corrupt
  bad[bad.size() - 6] = static_cast<char>(bad[bad.size() - 6] ^ 1);
  write_raw(cur, bad);
  w.lines.clear();
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "older");
  EXPECT_NE(w.lines.at(0).find("CRC-32 mismatch"), std::string::npos);

  write_raw(cur, encode_checkpoint("fault", "future", kCheckpointVersion + 1));  // other version
  w.lines.clear();
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "older");
  EXPECT_NE(w.lines.at(0).find("checkpoint format version"), std::string::npos);

  // a save over a bad current one keeps the good previous one
  save_checkpoint(d.str(), "s", "fault", "newest");
  EXPECT_EQ(decode_checkpoint(read_file(previous_checkpoint_path(d.str(), "s")), "fault"), "older");

  // both bad: nothing, with a warning for each
  write_raw(cur, "junk");
  write_raw(previous_checkpoint_path(d.str(), "s"), "");
  w.lines.clear();
  EXPECT_FALSE(load_checkpoint(d.str(), "s", "fault", w.sink()).has_value());
  EXPECT_EQ(w.lines.size(), 2u);

  // current missing (interrupted save): the previous one, with a note
  save_checkpoint(d.str(), "s", "fault", "a");
  save_checkpoint(d.str(), "s", "fault", "b");
  fs::remove(cur);
  w.lines.clear();
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", w.sink()), "a");
  EXPECT_EQ(w.lines.at(0), cur + ": missing (a save was interrupted)");
}

// The rotation reads the current file through a 1 MiB buffer to decide whether it is worth
// keeping; a payload of several buffers must be checked whole: a flip in its last part, a cut
// at its end or a bad CRC makes the current one not worth keeping over the good previous one.
TEST(Checkpoint, RotationChecksTheWholeFileInChunks) {
  TempDir d("ckpt_chunks");
  std::string big(2'600'000, '\0');  // three chunks
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>((i * 131) ^ (i >> 9));
  const std::string cur = checkpoint_path(d.str(), "s"), prev = previous_checkpoint_path(d.str(), "s");
  save_checkpoint(d.str(), "s", "fault", "A" + big);
  save_checkpoint(d.str(), "s", "fault", "B" + big);
  EXPECT_EQ(decode_checkpoint(read_file(prev), "fault")[0], 'A');  // the good one, rotated
  const std::string good = read_file(cur);
  std::string flipped = good;
  flipped[good.size() - 100] = static_cast<char>(flipped[good.size() - 100] ^ 0x10);  // last chunk
  std::string bad_crc = good;
  bad_crc.back() = static_cast<char>(bad_crc.back() ^ 1);
  for (const std::string& bad : {flipped, good.substr(0, good.size() - 1), bad_crc, good + "x",
                                 encode_checkpoint("consolidation", "B" + big), std::string("SCARP")}) {
    save_checkpoint(d.str(), "s", "fault", "A" + big);
    save_checkpoint(d.str(), "s", "fault", "X" + big);  // prev: a good "A"
    write_raw(cur, bad);
    save_checkpoint(d.str(), "s", "fault", "C" + big);
    EXPECT_EQ(decode_checkpoint(read_file(prev), "fault")[0], 'A') << bad.size();  // kept
    EXPECT_EQ(decode_checkpoint(read_file(cur), "fault")[0], 'C');
  }
  // a good multi-chunk current one is rotated
  save_checkpoint(d.str(), "s", "fault", "D" + big);
  EXPECT_EQ(decode_checkpoint(read_file(prev), "fault")[0], 'C');
}

TEST(Checkpoint, FailedWriteLeavesThePreviousFileIntact) {
  TempDir d("ckpt_failed_write");
  save_checkpoint(d.str(), "s", "fault", "first");
  save_checkpoint(d.str(), "s", "fault", "second");
  const std::string cur = checkpoint_path(d.str(), "s");
  const std::string before = read_file(cur);
  // The save's first write cannot land: its target name is taken by a folder (works as root).
  fs::create_directories(d.path / "s.next.ckpt" / "blocker");
  try {
    save_checkpoint(d.str(), "s", "fault", "third");
    FAIL() << "expected a RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + (d.path / "s.next.ckpt").string()),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_EQ(read_file(cur), before);
  EXPECT_EQ(*load_checkpoint(d.str(), "s", "fault", [](const std::string&) {}), "second");
  fs::remove_all(d.path / "s.next.ckpt");

  if (::geteuid() != 0) {  // permissions do not stop root
    fs::permissions(d.path, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(save_checkpoint(d.str(), "s", "fault", "third"), RunError);
    fs::permissions(d.path, fs::perms::owner_all);
    EXPECT_EQ(read_file(cur), before);
  }
  // a folder that cannot be created
  EXPECT_THROW(save_checkpoint(cur + "/sub", "s", "fault", "x"), RunError);
}

TEST(Checkpoint, WorldStateRoundTrip) {
  World w;
  BallMaterial mat;
  for (int i = 0; i < 20; ++i) w.add_ball(0.003 * i, 0.002 + 0.001 * (i % 3), 0.0015, mat);
  w.add_wall(Wall{-0.01, 0.0, 0.07, 0.0});
  w.step(50);
  std::ostringstream o;
  w.save_state(o);
  const double throw_done = 0.0123;  // a stage's own progress, after the world
  o.write(reinterpret_cast<const char*>(&throw_done), sizeof throw_done);
  TempDir d("ckpt_world");
  save_checkpoint(d.str(), "fault_40g", "fault", o.str());
  const auto p = load_checkpoint(d.str(), "fault_40g", "fault");
  ASSERT_TRUE(p.has_value());
  std::istringstream in(*p);
  World r;
  r.load_state(in);
  double t = 0;
  in.read(reinterpret_cast<char*>(&t), sizeof t);
  EXPECT_EQ(t, throw_done);
  EXPECT_EQ(r.state_hash(), w.state_hash());
  EXPECT_EQ(r.step_count(), 50);
  w.step(30);
  r.step(30);
  EXPECT_EQ(r.state_hash(), w.state_hash());
}
