#include "swc/io/model_file.h"

#include <gtest/gtest.h>

#include <string>

#include "io/temp_dir.h"
#include "swc/core/error.h"

namespace swc::io {
namespace {

using swc::testing::TempDir;
using swc::testing::write_all;

/// The message of the InvalidArgument thrown by f, or "" if none was thrown.
template <class F>
std::string invalid_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_INVALID(expr, ...)                                                         \
  do {                                                                                    \
    const std::string msg = invalid_message([&] { (void)(expr); });                       \
    EXPECT_FALSE(msg.empty()) << #expr " did not throw InvalidArgument";                  \
    for (const char* part : {__VA_ARGS__})                                                \
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg; \
  } while (false)

TEST(ModelFile, ParsesAllKeys) {
  const auto p = parse_model_json(
      R"({"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0.01})", "x.json");
  EXPECT_EQ(p.m1, 5.0);
  EXPECT_EQ(p.m2, 1.2);
  EXPECT_EQ(p.L, 0.4);
  EXPECT_EQ(p.b, 0.2);
  EXPECT_EQ(p.g, 9.81);
  EXPECT_EQ(p.slope, 0.01);
}

TEST(ModelFile, GravityAndSlopeDefault) {
  const auto p = parse_model_json(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "x.json");
  EXPECT_EQ(p.g, 9.81);
  EXPECT_EQ(p.slope, 0.0);
}

TEST(ModelFile, RejectsMissingRequiredKeys) {
  EXPECT_INVALID(parse_model_json(R"({"m2": 1.2, "L": 0.4, "b": 0.2})", "x.json"), "x.json",
                 "missing", "'m1'");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "L": 0.4, "b": 0.2})", "x.json"), "'m2'");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1.2, "b": 0.2})", "x.json"), "'L'");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1.2, "L": 0.4})", "x.json"), "'b'");
}

TEST(ModelFile, RejectsUnknownKeyNamingIt) {
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "M": 5})", "x.json"),
                 "x.json", "unknown key 'M'");
  // Keys are case-sensitive.
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1.2, "l": 0.4, "b": 0.2})", "x.json"),
                 "unknown key 'l'");
}

TEST(ModelFile, RejectsNonNumbers) {
  EXPECT_INVALID(parse_model_json(R"({"m1": "2", "m2": 1.2, "L": 0.4, "b": 0.2})", "x.json"), "m1",
                 "number");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": null, "L": 0.4, "b": 0.2})", "x.json"), "m2",
                 "number");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1, "L": true, "b": 0.2})", "x.json"), "L");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1, "L": 0.4, "b": [0.2]})", "x.json"), "b");
}

TEST(ModelFile, RejectsNonObjectsAndDuplicates) {
  EXPECT_INVALID(parse_model_json("[1, 2]", "x.json"), "x.json", "object");
  EXPECT_INVALID(parse_model_json("3", "x.json"), "object");
  EXPECT_INVALID(
      parse_model_json(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "b": 0.3})", "x.json"), "'b'",
      "more than once");
}

TEST(ModelFile, MalformedJsonGivesFileAndPosition) {
  EXPECT_INVALID(parse_model_json("{\"m1\": 2,\n \"m2\": }", "bad.json"), "bad.json",
                 "malformed JSON", "line 2", "column");
  EXPECT_INVALID(parse_model_json("", "empty.json"), "empty.json", "malformed JSON");
  EXPECT_INVALID(parse_model_json(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2} x)", "t.json"),
                 "t.json", "malformed JSON");
  // nan and inf are not JSON; a number too large for a double is rejected by the parser.
  EXPECT_INVALID(parse_model_json(R"({"m1": NaN, "m2": 1.2, "L": 0.4, "b": 0.2})", "n.json"),
                 "malformed JSON");
  EXPECT_INVALID(parse_model_json(R"({"m1": 1e400, "m2": 1.2, "L": 0.4, "b": 0.2})", "o.json"),
                 "o.json", "1e400");
}

TEST(ModelFile, ReadsFileAndReportsMissingFile) {
  TempDir dir;
  const std::string path = dir.file("fig5.json");
  write_all(path, R"({"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0})");
  EXPECT_EQ(read_model_file(path).m1, 5.0);
  EXPECT_INVALID(read_model_file(dir.file("nope.json")), "nope.json", "cannot be read");
}

TEST(ModelFile, LoadModelValidatesRanges) {
  TempDir dir;
  const std::string path = dir.file("m.json");
  auto with = [&](const std::string& body) {
    write_all(path, body);
    return load_model(path, {});
  };
  EXPECT_INVALID(with(R"({"m1": 0, "m2": 1.2, "L": 0.4, "b": 0.2})"), "m1", "m1 > 0");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": -1, "L": 0.4, "b": 0.2})"), "m2", "m2 > 0");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0, "b": 0})"), "L", "L > 0");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": -0.1})"), "b", "0 < b <= L");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0})"), "b = 0", "0 < b <= L");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.5})"), "b = 0.5", "b <= L");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 0})"), "g");
  EXPECT_INVALID(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "slope": 1})"), "slope");
  EXPECT_NO_THROW(with(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.4})"));
}

TEST(ModelFile, OverridesApplyInOrderThenValidate) {
  TempDir dir;
  const std::string path = dir.file("m.json");
  write_all(path, R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})");
  const auto p = load_model(path, {"b=0.25", "m1=5", "b=2.5e-1", "slope=-0.01", "g=9.8"});
  EXPECT_EQ(p.b, 0.25);
  EXPECT_EQ(p.m1, 5.0);
  EXPECT_EQ(p.slope, -0.01);
  EXPECT_EQ(p.g, 9.8);
  // An override that leaves the model invalid fails validation, naming the parameter.
  EXPECT_INVALID(load_model(path, {"b=0.5"}), "b = 0.5", "L = 0.4");
  EXPECT_INVALID(load_model(path, {"L=-1"}), "L = -1");
}

TEST(ModelFile, OverrideRejections) {
  CompassParams p;
  EXPECT_INVALID(apply_override(p, "M=5"), "--set", "unknown key 'M'");
  EXPECT_INVALID(apply_override(p, "b"), "--set", "KEY=VALUE");
  EXPECT_INVALID(apply_override(p, "b="), "--set", "b", "finite number");
  EXPECT_INVALID(apply_override(p, "b=0.25x"), "b", "0.25x");
  // One number parser for every command (io/number.h): blanks around the number are allowed, as
  // in --x0 and CSV cells.
  CompassParams q;
  EXPECT_NO_THROW(apply_override(q, "b= 0.25 "));
  EXPECT_EQ(q.b, 0.25);
  EXPECT_INVALID(apply_override(p, "b=0.2,0.3"), "b");
  EXPECT_INVALID(apply_override(p, "m1=nan"), "m1", "nan", "finite");
  EXPECT_INVALID(apply_override(p, "m1=inf"), "m1", "inf", "finite");
  EXPECT_INVALID(apply_override(p, "m1=-inf"), "m1", "finite");
  EXPECT_INVALID(apply_override(p, "m1=1e400"), "m1");
  EXPECT_EQ(p.b, CompassParams{}.b) << "a rejected override must not change the model";
}

TEST(ModelFile, ToJsonRoundTrips) {
  CompassParams p;
  p.m1 = 0.1 + 0.2;
  p.m2 = 1.0 / 3.0;
  p.L = 0.4;
  p.b = 0.4 * (1.0 - 1e-16);
  p.g = 9.81;
  p.slope = -1e-300;
  const std::string j = to_json(p);
  EXPECT_EQ(j.find('\n'), std::string::npos);
  EXPECT_EQ(j.rfind(R"({"m1":)", 0), 0u) << j;
  const auto q = parse_model_json(j, "to_json");
  EXPECT_EQ(q.m1, p.m1);
  EXPECT_EQ(q.m2, p.m2);
  EXPECT_EQ(q.L, p.L);
  EXPECT_EQ(q.b, p.b);
  EXPECT_EQ(q.g, p.g);
  EXPECT_EQ(q.slope, p.slope);
}

}  // namespace
}  // namespace swc::io
