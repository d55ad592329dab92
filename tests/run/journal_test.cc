#include "swc/run/journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "swc/core/error.h"

namespace swc::run {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << bytes;
}

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swc_journal_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    path_ = (dir_ / "out.csv.journal").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
  const std::string id_ = R"({"format":1,"command":"region","arguments":{"--pc":["-3:3:13"]}})";
};

TEST(Crc32, MatchesTheStandardCheckValues) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  // Continuation: crc of a concatenation from the crc of its first part.
  EXPECT_EQ(crc32("56789", crc32("1234")), 0xCBF43926u);
}

TEST(Fnv1a64, MatchesTheReferenceValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST_F(JournalTest, BlocksWrittenAreTheBlocksResumed) {
  {
    Journal j = Journal::create(path_, id_);
    j.append({0, 30, 10, 2, std::string("block two\0x", 11)});
    j.append({0, 30, 10, 0, "block zero"});
    j.append({1, 1, 1, 0, ""});
  }
  std::vector<JournalBlock> b;
  Journal j = Journal::resume(path_, id_, b);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].map, 0u);
  EXPECT_EQ(b[0].n_items, 30u);
  EXPECT_EQ(b[0].block_size, 10u);
  EXPECT_EQ(b[0].block, 2u);
  EXPECT_EQ(b[0].bytes, std::string("block two\0x", 11));
  EXPECT_EQ(b[1].bytes, "block zero");
  EXPECT_EQ(b[2].map, 1u);
  EXPECT_EQ(b[2].bytes, "");
  EXPECT_EQ(j.damaged_bytes(), 0u);
  j.remove();
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(JournalTest, CreateRefusesAnExistingJournal) {
  { Journal::create(path_, id_); }
  EXPECT_THROW(Journal::create(path_, id_), InvalidArgument);
}

TEST_F(JournalTest, AnotherIdentityIsRefusedNamingTheField) {
  { Journal::create(path_, id_); }
  std::vector<JournalBlock> b;
  const std::string other = R"({"format":1,"command":"region","arguments":{"--pc":["-3:3:11"]}})";
  try {
    Journal::resume(path_, other, b);
    FAIL() << "resumed a journal of other arguments";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("--pc"), std::string::npos) << e.what();
  }
}

TEST_F(JournalTest, ATornOrCorruptedLastRecordIsCutAndTheRestKept) {
  {
    Journal j = Journal::create(path_, id_);
    j.append({0, 16, 4, 0, "aaaa"});
    j.append({0, 16, 4, 1, "bbbb"});
  }
  const std::string good = read_file(path_);
  const std::string third = Journal::encode_record('B', std::string(20, 'c'));
  // Every proper prefix of a third record (a kill in the middle of its write), and the full
  // record with one bit flipped anywhere in it.
  for (std::size_t cut = 1; cut < third.size(); ++cut) {
    write_file(path_, good + third.substr(0, cut));
    std::vector<JournalBlock> b;
    Journal j = Journal::resume(path_, id_, b);
    ASSERT_EQ(b.size(), 2u) << "cut " << cut;
    EXPECT_EQ(j.damaged_bytes(), cut);
    EXPECT_EQ(read_file(path_), good) << "the damaged tail is truncated";
  }
  for (std::size_t k = 0; k < third.size(); ++k) {
    std::string bad = third;
    bad[k] = static_cast<char>(bad[k] ^ 0x10);
    write_file(path_, good + bad);
    std::vector<JournalBlock> b;
    Journal j = Journal::resume(path_, id_, b);
    EXPECT_EQ(b.size(), 2u) << "flipped byte " << k;
    EXPECT_EQ(j.damaged_bytes(), bad.size());
  }
  // Appending after the cut makes a journal with the redone block.
  write_file(path_, good + third.substr(0, 7));
  {
    std::vector<JournalBlock> b;
    Journal j = Journal::resume(path_, id_, b);
    j.append({0, 16, 4, 2, "cccc"});
  }
  std::vector<JournalBlock> b;
  Journal::resume(path_, id_, b);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[2].bytes, "cccc");
}

TEST_F(JournalTest, ADamagedHeaderIsRefused) {
  { Journal::create(path_, id_); }
  std::string s = read_file(path_);
  s[8] = static_cast<char>(s[8] ^ 1);
  write_file(path_, s);
  std::vector<JournalBlock> b;
  EXPECT_THROW(Journal::resume(path_, id_, b), InvalidArgument);
  write_file(path_, "not a journal at all");
  EXPECT_THROW(Journal::resume(path_, id_, b), InvalidArgument);
}

}  // namespace
}  // namespace swc::run
