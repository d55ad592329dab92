// The one CSV reader (swc/io/csv_reader.h) and the one number parser (swc/io/number.h): every odd
// input in one place. The commands that read CSV (batch --x0-csv, floquet --from, continue
// --start) and numbers (--x0, --grid, --set, --at, --start of optimize, axes A:B:N) go through
// these two, so what is accepted or refused here is accepted or refused by all of them.
#include "swc/io/csv_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/io/number.h"

namespace swc::io {
namespace {

using swc::testing::TempDir;
using swc::testing::write_all;

// --- numbers ---------------------------------------------------------------------------------

TEST(Number, AcceptsDecimalFormsWholeText) {
  EXPECT_EQ(*to_double("0.25"), 0.25);
  EXPECT_EQ(*to_double("+0.25"), 0.25);
  EXPECT_EQ(*to_double("-0.25"), -0.25);
  EXPECT_EQ(*to_double(" 2.5e-1\t"), 0.25);
  EXPECT_EQ(*to_double(".5"), 0.5);
  EXPECT_EQ(*to_double("5."), 5.0);
  EXPECT_EQ(*to_double("1E3"), 1000.0);
  EXPECT_EQ(*to_double("0.1"), 0.1);        // correctly rounded, the same double as the literal
  EXPECT_EQ(*to_double("1e-320"), 1e-320);  // subnormal: kept
  EXPECT_EQ(*to_double("1e-400"), 0.0);     // underflow: the nearest double
  EXPECT_TRUE(std::signbit(*to_double("-0")));
}

TEST(Number, RefusesEverythingElse) {
  for (const char* bad :
       {"",    " ",   "+",   "-",   "0.25x", "x0.25", "1,5",      "0x10",  "1e",     "e5",    "--1",
        "+-1", "1 2", "nan", "NaN", "inf",   "-inf",  "Infinity", "1e999", "-1e999", "0.25\r"})
    EXPECT_FALSE(to_double(bad).has_value()) << "'" << bad << "'";
}

TEST(Number, NonFiniteOnlyWhenAllowed) {
  EXPECT_TRUE(std::isnan(*to_double("nan", true)));
  EXPECT_TRUE(std::isnan(*to_double("NAN", true)));
  EXPECT_EQ(*to_double("inf", true), INFINITY);
  EXPECT_EQ(*to_double("-Infinity", true), -INFINITY);
  EXPECT_FALSE(to_double("1e999", true).has_value());  // an overflow is not an infinity
}

TEST(Number, MessagesNameWhatTheTextAndTheExpectation) {
  EXPECT_EQ(parse_number("1.5", "--at q"), 1.5);
  EXPECT_INVALID(parse_number("1.5x", "--at q"), "--at q = '1.5x' is invalid: expected a finite");
  EXPECT_INVALID(parse_number("nan", "--set b"), "--set b = 'nan'", "finite");
  EXPECT_EQ(parse_count("41", "N", 1, 100), 41);
  EXPECT_EQ(parse_count("4.1e1", "N", 1, 100), 41);
  EXPECT_INVALID(parse_count("41.5", "N", 1, 100), "N = '41.5'", "integer 1 <= n <= 100");
  EXPECT_INVALID(parse_count("0", "N", 1, 100), "N = '0'", "1 <= n <= 100");
  EXPECT_INVALID(parse_count("1e9", "N", 1, 100), "N = '1e9'");
}

// --- CSV ------------------------------------------------------------------------------------

TEST(CsvReader, HeaderCommentsBlankLinesAndRows) {
  const CsvTable t = parse_csv(
      "# swc 0.1.0\n# command: swc fixed-point ...\n\nq1, q2 ,status\n  # late comment\n"
      "0.5,-0.5,converged\n\n1,2,failed\n",
      "test.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"q1", "q2", "status"}));
  EXPECT_EQ(t.header_line, 4);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 6);
  EXPECT_EQ(t.rows[1].line, 8);
  EXPECT_EQ(t.rows[0].cells[2], "converged");
  EXPECT_EQ(t.number(0, t.column("q2")), -0.5);
  EXPECT_EQ(t.column("qd1"), -1);
}

TEST(CsvReader, CrlfTrailingNewlineAndBomReadTheSame) {
  const std::string lf = "a,b\n1,2\n3,4\n";
  for (const std::string& text :
       {lf, std::string("a,b\r\n1,2\r\n3,4\r\n"), std::string("a,b\n1,2\n3,4"),
        std::string("a,b\r\n1,2\r\n3,4"), std::string("\xEF\xBB\xBF") + lf}) {
    const CsvTable t = parse_csv(text, "t.csv");
    ASSERT_EQ(t.header, (std::vector<std::string>{"a", "b"})) << text;
    ASSERT_EQ(t.rows.size(), 2u) << text;
    EXPECT_EQ(t.number(1, 1), 4.0) << text;
    EXPECT_EQ(t.rows[1].cells[1], "4") << "no '\\r' left in the last cell";
  }
}

TEST(CsvReader, EmptyFileAndCommentsOnlyHaveNoHeader) {
  EXPECT_INVALID(parse_csv("", "e.csv"), "e.csv has no header row", "empty");
  EXPECT_INVALID(parse_csv("# only a comment\n\n", "c.csv"), "c.csv has no header row");
  EXPECT_INVALID(parse_csv("\r\n", "crlf.csv"), "crlf.csv has no header row");
}

TEST(CsvReader, HeaderOnlyIsATableWithoutRows) {
  const CsvTable t = parse_csv("q1,q2\n", "h.csv");
  EXPECT_TRUE(t.rows.empty());
  EXPECT_INVALID(t.require_rows(), "h.csv has no data rows");
}

TEST(CsvReader, WrongNumberOfCellsNamesTheLine) {
  EXPECT_INVALID(parse_csv("# c\na,b,c\n1,2,3\n4,5\n", "w.csv"), "w.csv line 4 has 2 cells",
                 "expected 3", "line 2");
  EXPECT_INVALID(parse_csv("a,b\n1,2,3\n", "w.csv"), "line 2 has 3 cells");
  EXPECT_INVALID(parse_csv("a,b\n1,2,\n", "w.csv"), "line 2 has 3 cells");  // trailing comma
}

TEST(CsvReader, EmptyCellsAreTextNotNumbers) {
  const CsvTable t = parse_csv("a,b\n1,\n", "x.csv");
  EXPECT_EQ(t.rows[0].cells[1], "");
  EXPECT_INVALID(t.number(0, 1), "x.csv line 2: b = '' is invalid: expected a finite number");
}

TEST(CsvReader, NanAndInfCellsAreKeptAsTextAndRefusedAsNumbers) {
  const CsvTable t = parse_csv("q1,lambda\n0.5,nan\n-inf,1\n", "n.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].cells[1], "nan");
  EXPECT_EQ(t.number(0, 0), 0.5);
  EXPECT_INVALID(t.number(0, 1), "n.csv line 2: lambda = 'nan'", "finite");
  EXPECT_INVALID(t.number(1, 0), "n.csv line 3: q1 = '-inf'");
}

TEST(CsvReader, QuotesAndBadHeadersAreRefused) {
  EXPECT_INVALID(parse_csv("a,b\n\"1\",2\n", "q.csv"), "q.csv line 2", "quoted cells");
  EXPECT_INVALID(parse_csv("a,,b\n", "h.csv"), "h.csv line 1", "column 2 has no name");
  EXPECT_INVALID(parse_csv("a,b,a\n", "h.csv"), "column a appears twice");
  EXPECT_INVALID(parse_csv(std::string("a,b\n1,\0\n", 8), "z.csv"), "z.csv line 2", "NUL");
}

TEST(CsvReader, RequireColumnNamesTheHeaderAndTheExpectation) {
  const CsvTable t = parse_csv("# c\nq1,q2\n1,2\n", "s.csv");
  EXPECT_EQ(t.require_column("q2", "q1,q2"), 1);
  EXPECT_INVALID(t.require_column("qd1", "columns q1,q2,qd1,qd2"),
                 "s.csv line 2: the header 'q1,q2' has no column qd1: expected columns q1,q2,qd1");
}

TEST(CsvReader, ReadsFilesInBinaryAndNamesUnreadableOnes) {
  TempDir dir;
  write_all(dir.file("crlf.csv"), "# swc\r\nq1,q2\r\n1,2\r\n");
  const CsvTable t = read_csv(dir.file("crlf.csv"), "--start 'crlf.csv'");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].cells[1], "2");
  EXPECT_INVALID(read_csv(dir.file("missing.csv"), "--start 'missing.csv'"),
                 "--start 'missing.csv' cannot be read");
}

}  // namespace
}  // namespace swc::io
