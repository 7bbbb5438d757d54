// Checkpoint files: the state archive, whole-or-nothing files with a checksum, the two kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mps/core/state_archive.hpp"
#include "mps/core/types.hpp"
#include "mps/io/checkpoint_file.hpp"

namespace mps {
namespace {

namespace fs = std::filesystem;

TEST(StateArchive, ValuesVectorsAndTextComeBackAsTheyWent) {
  StateWriter w;
  w.section("first");
  w.put(3.25);
  w.put(Vec<2>(1.5, -2.0));
  w.put_vector(std::vector<Vec<2>>{{0.1, 0.2}, {0.3, 0.4}});
  w.put_vector(std::vector<std::uint8_t>{1, 0, 1});
  w.put_string("where it was");
  StateReader r(w.bytes());
  r.section("first");
  EXPECT_EQ(r.get<double>(), 3.25);
  EXPECT_EQ(r.get<Vec<2>>(), Vec<2>(1.5, -2.0));
  std::vector<Vec<2>> x;
  r.get_vector(x);
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[1], Vec<2>(0.3, 0.4));
  std::vector<std::uint8_t> flags;
  r.get_vector(flags);
  EXPECT_EQ(flags, (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_EQ(r.get_string(), "where it was");
  EXPECT_TRUE(r.done());
}

TEST(StateArchive, AnotherSectionOrAShortStateIsRefusedWithTheReason) {
  StateWriter w;
  w.section("particles");
  w.put_vector(std::vector<double>(100, 1.0));
  {
    StateReader r(w.bytes());
    try {
      r.section("bodies");
      FAIL();
    } catch (const StateError& e) {
      EXPECT_NE(std::string(e.what()).find("expected its section 'bodies', found 'particles'"),
                std::string::npos);
    }
  }
  const std::string cut = w.bytes().substr(0, w.bytes().size() - 8);
  StateReader r(cut);
  r.section("particles");
  std::vector<double> v;
  EXPECT_THROW(r.get_vector(v), StateError);
}

Checkpoint example(std::int64_t step) {
  Checkpoint c;
  c.identity = {"build", "commit", "case", 42};
  c.step = step;
  c.time = 1e-3 * static_cast<double>(step);
  c.outputs.sensors_bytes = 1234;
  c.outputs.solver_bytes = 99;
  c.outputs.snapshots = {{0.0, "particles_000000.vtu"}, {0.05, "particles_000001.vtu"}};
  c.state = std::string(1000, 'x') + std::to_string(step);
  return c;
}

TEST(CheckpointFile, ADamagedOrCutFileIsSeen) {
  const std::string bytes = encode_checkpoint(example(7));
  const Checkpoint back = decode_checkpoint(bytes);
  EXPECT_EQ(back.step, 7);
  EXPECT_EQ(back.identity.particles_fingerprint, 42u);
  EXPECT_EQ(back.outputs.snapshots, example(7).outputs.snapshots);
  EXPECT_EQ(back.state, example(7).state);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_THROW(decode_checkpoint(flipped), StateError);
  EXPECT_THROW(decode_checkpoint(bytes.substr(0, bytes.size() - 1)), StateError);
  EXPECT_THROW(decode_checkpoint("not a checkpoint"), StateError);
}

TEST(CheckpointFile, TheNewestTwoAreKeptAndAWholeOneIsFound) {
  const fs::path folder = fs::temp_directory_path() / "mps_checkpoint_test";
  fs::remove_all(folder);
  fs::create_directories(folder);
  EXPECT_THROW(read_newest_checkpoint(folder), StateError);
  for (int step : {10, 20, 30}) write_checkpoint(folder, example(step));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"checkpoint.mps", "checkpoint.previous.mps"}));
  EXPECT_EQ(read_newest_checkpoint(folder).checkpoint.step, 30);
  // the newest torn (cut in half): the one before serves, and the reader says why it passed the other over
  const fs::path newest = folder / "checkpoint.mps";
  fs::resize_file(newest, fs::file_size(newest) / 2);
  const FoundCheckpoint found = read_newest_checkpoint(folder);
  EXPECT_EQ(found.checkpoint.step, 20);
  ASSERT_EQ(found.passed_over.size(), 1u);
  EXPECT_NE(found.passed_over[0].find("checkpoint.mps: damaged or cut short"), std::string::npos);
  // both damaged: refused, with the reason for each
  fs::resize_file(folder / "checkpoint.previous.mps", 10);
  try {
    read_newest_checkpoint(folder);
    FAIL();
  } catch (const StateError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("checkpoint.mps: damaged"), std::string::npos) << what;
    EXPECT_NE(what.find("checkpoint.previous.mps: "), std::string::npos) << what;
  }
  remove_checkpoints(folder);
  EXPECT_TRUE(fs::is_empty(folder));
  fs::remove_all(folder);
}

}  // namespace
}  // namespace mps
