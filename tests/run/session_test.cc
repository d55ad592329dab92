#include "swc/run/session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/reversed_transport.h"
#include "swc/core/error.h"
#include "swc/run/journal.h"

namespace swc::run {
namespace {

namespace fs = std::filesystem;

using testing::ReversedTransport;

std::vector<double> squares(std::size_t n, std::size_t block, std::vector<std::size_t>* calls) {
  return map_items<double>(
      "items", n, block,
      [&](std::size_t b, std::size_t e) {
        if (calls) calls->push_back(b);
        std::vector<double> v;
        for (std::size_t i = b; i < e; ++i) v.push_back(static_cast<double>(i * i) / 7.0);
        return v;
      },
      [](ByteWriter& w, double x) { w.put(x); }, [](ByteReader& r) { return r.get<double>(); });
}

TEST(Session, MapItemsReturnsItemOrderWhateverTheBlockOrder) {
  std::vector<double> want;
  for (std::size_t i = 0; i < 23; ++i) want.push_back(static_cast<double>(i * i) / 7.0);
  EXPECT_EQ(squares(23, 5, nullptr), want);  // the default local session
  ReversedTransport t;
  Session s({}, &t);
  ScopedSession use(s);
  std::vector<std::size_t> calls;
  EXPECT_EQ(squares(23, 5, &calls), want);
  EXPECT_EQ(calls, (std::vector<std::size_t>{20, 15, 10, 5, 0}));
  EXPECT_EQ(squares(0, 5, nullptr), std::vector<double>{});
}

TEST(Session, AMapInsideABlockRunsLocally) {
  ReversedTransport t;
  Session s({}, &t);
  ScopedSession use(s);
  const auto outer = map_items<double>(
      "outer", 2, 1,
      [&](std::size_t b, std::size_t) {
        EXPECT_NE(&current_session(), &s);
        const auto inner = squares(4, 1, nullptr);
        return std::vector<double>{inner[3] + static_cast<double>(b)};
      },
      [](ByteWriter& w, double x) { w.put(x); }, [](ByteReader& r) { return r.get<double>(); });
  EXPECT_EQ(outer, (std::vector<double>{9.0 / 7.0, 9.0 / 7.0 + 1.0}));
  EXPECT_EQ(&current_session(), &s);
}

class SessionJournal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swc_session_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    o_.journal = (dir_ / "x.journal").string();
    o_.identity = R"({"command":"test"})";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  SessionOptions o_;
};

TEST_F(SessionJournal, ResumeComputesOnlyTheMissingBlocksOfEveryMap) {
  std::vector<double> first, second;
  {
    Session s(o_);
    ScopedSession use(s);
    first = squares(10, 3, nullptr);  // map 0: 4 blocks
    second = squares(6, 2, nullptr);  // map 1: 3 blocks
    EXPECT_EQ(s.blocks_computed(), 7u);
    // no complete(): the run "was killed" before its output was written
  }
  ASSERT_TRUE(fs::exists(o_.journal));
  // Drop the last two records (map 1's blocks 1 and 2), as if killed before they were written.
  {
    std::vector<JournalBlock> b;
    Journal::resume(o_.journal, o_.identity, b);
    ASSERT_EQ(b.size(), 7u);
    std::error_code ec;
    fs::remove(o_.journal, ec);
    Journal j = Journal::create(o_.journal, o_.identity);
    for (std::size_t k = 0; k < 5; ++k) j.append(b[k]);
  }
  o_.resume = true;
  Session s(o_);
  ScopedSession use(s);
  std::vector<std::size_t> calls0, calls1;
  EXPECT_EQ(squares(10, 3, &calls0), first);
  EXPECT_EQ(squares(6, 2, &calls1), second);
  EXPECT_TRUE(calls0.empty());
  EXPECT_EQ(calls1, (std::vector<std::size_t>{2, 4}));  // items 2..3 and 4..5
  EXPECT_EQ(s.blocks_resumed(), 5u);
  EXPECT_EQ(s.blocks_computed(), 2u);
  s.complete();
  EXPECT_FALSE(fs::exists(o_.journal));
}

TEST_F(SessionJournal, BlocksOfAnotherCutAreComputedAgainNotReused) {
  {
    Session s(o_);
    ScopedSession use(s);
    squares(12, 6, nullptr);  // 2 blocks of 6
  }
  o_.resume = true;
  Session s(o_);
  ScopedSession use(s);
  std::vector<std::size_t> calls;
  const auto r = squares(12, 4, &calls);  // the same map cut in 3 blocks of 4
  EXPECT_EQ(calls, (std::vector<std::size_t>{0, 4, 8}));
  EXPECT_EQ(s.blocks_resumed(), 0u);
  EXPECT_EQ(r.size(), 12u);
  EXPECT_EQ(r[11], 121.0 / 7.0);
}

TEST_F(SessionJournal, AnExistingJournalWithoutResumeOrOfAnotherRunIsRefused) {
  {
    Session s(o_);
    ScopedSession use(s);
    squares(4, 2, nullptr);
  }
  {
    Session s(o_);  // no resume
    ScopedSession use(s);
    EXPECT_THROW(squares(4, 2, nullptr), InvalidArgument);
  }
  o_.resume = true;
  o_.identity = R"({"command":"other"})";
  Session s(o_);
  ScopedSession use(s);
  EXPECT_THROW(squares(4, 2, nullptr), InvalidArgument);
  EXPECT_TRUE(fs::exists(o_.journal)) << "a refused journal is left as it was";
}

TEST_F(SessionJournal, ResumeWithoutAJournalStartsOne) {
  o_.resume = true;
  Session s(o_);
  ScopedSession use(s);
  EXPECT_EQ(squares(3, 1, nullptr).size(), 3u);
  EXPECT_TRUE(fs::exists(o_.journal));
  s.complete();
  EXPECT_FALSE(fs::exists(o_.journal));
}

TEST(Progress, LineSaysDoneTotalRateElapsedAndLeft) {
  EXPECT_EQ(Progress::format_line("swc region", "states", 25600, 100000, 2130.0, 12.0),
            "swc region: states 25600/100000 (25.6 %), 2130/s, elapsed 12 s, left 35 s");
  EXPECT_EQ(Progress::format_line("swc sweep", "switching angles", 5, 5, 0.5, 3725.0),
            "swc sweep: switching angles 5/5 (100.0 %), 0.5/s, elapsed 1 h 02 min, left 0 s");
  EXPECT_EQ(Progress::format_line("swc batch", "trajectories", 0, 10, 0.0, 0.0),
            "swc batch: trajectories 0/10 (0.0 %), 0/s, elapsed 0 s, left ?");
}

}  // namespace
}  // namespace swc::run
