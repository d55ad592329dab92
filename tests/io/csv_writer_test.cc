#include "swc/io/csv_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/io/atomic_file.h"

namespace swc::io {
namespace {

using swc::testing::read_all;
using swc::testing::TempDir;
using swc::testing::write_all;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(CsvWriter, CommentsThenHeaderThenRows) {
  TempDir dir;
  const std::string path = dir.file("out.csv");
  {
    CsvWriter w(path, {"swc simulate --model 'a b.json'", R"({"m1":5})", {"controller: swc-pd"}});
    w.comment("two\nlines");
    w.header({"t", "kind", "n"});
    w.row({0.5, "touchdown", 3});
    w.row({1.0, std::string("fall"), 4L});
    EXPECT_EQ(w.rows(), 2);
    w.commit();
  }
  const auto l = lines_of(read_all(path));
  ASSERT_EQ(l.size(), 9u);
  EXPECT_EQ(l[0], std::string("# swc ") + SWC_VERSION);
  EXPECT_EQ(l[1], "# command: swc simulate --model 'a b.json'");
  EXPECT_EQ(l[2], R"(# model: {"m1":5})");
  EXPECT_EQ(l[3], "# controller: swc-pd");
  EXPECT_EQ(l[4], "# two");
  EXPECT_EQ(l[5], "# lines");
  EXPECT_EQ(l[6], "t,kind,n");
  EXPECT_EQ(l[7], "0.5,touchdown,3");
  EXPECT_EQ(l[8], "1,fall,4");
}

TEST(CsvWriter, NumbersRoundTripWith17Digits) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::vector<double> values = {0.1,
                                1.0 / 3.0,
                                -0.0,
                                5e-324,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                std::nextafter(1.0, 2.0),
                                1e22,
                                123456789012345678.0};
  while (values.size() < 2000) {
    const std::uint64_t u = bits(rng);
    double v;
    std::memcpy(&v, &u, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  TempDir dir;
  const std::string path = dir.file("r.csv");
  CsvWriter w(path, {});
  w.header({"v"});
  for (double v : values) w.row({v});
  w.commit();
  const auto l = lines_of(read_all(path));
  ASSERT_EQ(l.size(), values.size() + 2);  // "# swc ..." and the header
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& s = l[i + 2];
    char* end = nullptr;
    const double back = std::strtod(s.c_str(), &end);
    EXPECT_EQ(*end, '\0') << s;
    EXPECT_TRUE(same_bits(back, values[i])) << s << " vs " << values[i];
    char printf_form[40];
    std::snprintf(printf_form, sizeof printf_form, "%.17g", values[i]);
    EXPECT_EQ(s, printf_form);
  }
}

TEST(CsvWriter, NonFiniteSpelledOut) {
  EXPECT_EQ(format_csv_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_csv_number(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_csv_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_csv_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_csv_number(0.2), "0.20000000000000001");
  EXPECT_EQ(format_csv_number(5.0), "5");
}

TEST(CsvWriter, NothingVisibleBeforeCommit) {
  TempDir dir;
  const std::string path = dir.file("out.csv");
  CsvWriter w(path, {});
  w.header({"a"});
  for (int i = 0; i < 100000; ++i) w.row({i});  // more than one internal buffer
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(dir.entries(), 1);  // only the temporary
  w.commit();
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(dir.entries(), 1);  // the temporary is gone
}

TEST(CsvWriter, DestroyedWithoutCommitLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("out.csv");
  EXPECT_THROW(
      {
        CsvWriter w(path, {"cmd", "", {}});
        w.header({"a", "b"});
        for (int i = 0; i < 50000; ++i) w.row({i, 0.5});
        throw std::runtime_error("failure half-way");
      },
      std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(dir.entries(), 0);
}

TEST(CsvWriter, FailedCommitKeepsTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("out.csv");
  write_all(path, "old\n");
  {
    CsvWriter w(path, {});
    w.header({"a"});
    w.row({1});
    // Abandoned: the old file is untouched and the temporary removed.
  }
  EXPECT_EQ(read_all(path), "old\n");
  EXPECT_EQ(dir.entries(), 1);
  {
    CsvWriter w(path, {});
    w.header({"a"});
    w.row({1});
    w.commit();
  }
  EXPECT_NE(read_all(path), "old\n");
}

TEST(CsvWriter, MisuseIsAnInternalError) {
  TempDir dir;
  CsvWriter w(dir.file("x.csv"), {});
  EXPECT_THROW(w.row({1.0}), InternalError);  // before the header
  w.header({"a", "b"});
  EXPECT_THROW(w.comment("late"), InternalError);
  EXPECT_THROW(w.header({"c"}), InternalError);
  EXPECT_THROW(w.row({1.0}), InternalError);               // too few cells
  EXPECT_THROW(w.row({1.0, 2.0, 3.0}), InternalError);     // too many
  EXPECT_THROW(w.row({1.0, "has,comma"}), InternalError);  // would break the table
  EXPECT_THROW(w.row({1.0, "has\nnewline"}), InternalError);
}

TEST(CsvWriter, MissingDirectoryIsInvalidArgument) {
  TempDir dir;
  EXPECT_THROW(CsvWriter(dir.file("no/such/dir/out.csv"), {}), InvalidArgument);
  EXPECT_THROW(CsvWriter(dir.file(""), {}), InvalidArgument);  // the directory itself
  EXPECT_EQ(dir.entries(), 0);
}

TEST(AtomicFile, WriteTextAtomic) {
  TempDir dir;
  const std::string path = dir.file("s.json");
  write_text_atomic(path, "{\"a\": 1}\n");
  EXPECT_EQ(read_all(path), "{\"a\": 1}\n");
  write_text_atomic(path, "{}\n");
  EXPECT_EQ(read_all(path), "{}\n");
  EXPECT_EQ(dir.entries(), 1);
}

TEST(AtomicFile, TemporaryIsBesideTheTarget) {
  TempDir dir;
  AtomicFile f(dir.file("a.txt"));
  EXPECT_EQ(f.temp_path(), dir.file("a.txt") + ".tmp." + std::to_string(::getpid()));
  EXPECT_TRUE(std::filesystem::exists(f.temp_path()));
}

TEST(AtomicFile, RequireWritablePath) {
  TempDir dir;
  EXPECT_NO_THROW(require_writable_path(dir.file("ok.csv"), "--out"));
  auto message = [](const std::string& p) {
    try {
      require_writable_path(p, "--out");
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(dir.file("missing/x.csv")).find("--out"), std::string::npos);
  EXPECT_NE(message(dir.file("missing/x.csv")).find("does not exist"), std::string::npos);
  EXPECT_NE(message(dir.file("")).find("is a directory"), std::string::npos);
  EXPECT_NE(message("").find("empty"), std::string::npos);
  EXPECT_EQ(dir.entries(), 0);
}

}  // namespace
}  // namespace swc::io
