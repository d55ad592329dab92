#include "swc/io/model_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/registry/load_model.h"

namespace swc::io {
namespace {

using registry::apply_override;  // the compass form; ModelSpec's is io's (ADL)
using registry::load_model;
using registry::load_model_spec;
using registry::parse_model_json;
using registry::parse_model_spec;
using registry::read_model_file;
using registry::read_model_spec;
using swc::testing::TempDir;
using swc::testing::write_all;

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

TEST(ModelFile, KindDefaultsToCompassAndNamesIt) {
  const auto a = parse_model_spec(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "a.json");
  EXPECT_EQ(a.kind(), ModelKind::Compass);
  const auto b =
      parse_model_spec(R"({"kind": "compass", "m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "b.json");
  EXPECT_EQ(b.kind(), ModelKind::Compass);
  EXPECT_EQ(b.compass("test").m1, 2.0);
  EXPECT_EQ(
      parse_model_json(R"({"kind": "compass", "m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "c.json")
          .b,
      0.2);
  EXPECT_INVALID(parse_model_spec(R"({"kind": "biped", "m1": 2})", "k.json"), "k.json",
                 "kind = \"biped\"", "compass, rimless_wheel");
  EXPECT_INVALID(parse_model_spec(R"({"kind": 3, "m1": 2})", "k.json"), "kind", "string");
  EXPECT_INVALID(parse_model_spec(R"({"kind": "compass", "kind": "compass", "m1": 2})", "k.json"),
                 "'kind'", "more than once");
}

TEST(ModelFile, RimlessWheelParsesAndDefaults) {
  const auto m = parse_model_spec(
      R"({"kind": "rimless_wheel", "m": 2, "l": 0.5, "spokes": 8, "g": 9.8, "slope": 0.08})",
      "rw.json");
  ASSERT_EQ(m.kind(), ModelKind::RimlessWheel);
  const RimlessWheelModel& w = m.rimless_wheel("test");
  EXPECT_EQ(w.m, 2.0);
  EXPECT_EQ(w.l, 0.5);
  EXPECT_EQ(w.spokes, 8);
  EXPECT_EQ(w.g, 9.8);
  EXPECT_EQ(w.slope, 0.08);
  const RimlessWheelParams p = w.params();
  EXPECT_EQ(p.l, 0.5);
  EXPECT_DOUBLE_EQ(p.alpha, 3.141592653589793 / 8.0);
  EXPECT_EQ(p.gamma, 0.08);
  EXPECT_EQ(p.g, 9.8);
  const auto d =
      parse_model_spec(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 5})", "d.json");
  EXPECT_EQ(d.rimless_wheel("test").g, 9.81);
  EXPECT_EQ(d.rimless_wheel("test").slope, 0.0);
  // 8.0 is the integer 8.
  EXPECT_EQ(parse_model_spec(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8.0})", "e")
                .rimless_wheel("test")
                .spokes,
            8);
}

TEST(ModelFile, RimlessWheelRejectionsNameTheKeyAndValue) {
  const auto wheel = [](const std::string& rest) {
    return parse_model_spec(R"({"kind": "rimless_wheel", )" + rest + "}", "rw.json");
  };
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 8, "m1": 5)"), "rw.json", "unknown key 'm1'",
                 "kind rimless_wheel", "m, l, spokes, g, slope");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 8, "alpha": 0.3)"), "unknown key 'alpha'");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1)"), "missing required key 'spokes'");
  EXPECT_INVALID(wheel(R"("l": 1, "spokes": 8)"), "missing required key 'm'");
  EXPECT_INVALID(wheel(R"("m": 1, "spokes": 8)"), "missing required key 'l'");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 8.5)"), "spokes = 8.5", "integer");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 2)"), "spokes = 2", "3 <= spokes <= 1000");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 1e12)"), "spokes = 1e+12 is invalid");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": "8")"), "spokes", "number");
  EXPECT_INVALID(wheel(R"("m": 1, "l": 1, "spokes": 8, "spokes": 9)"), "'spokes'",
                 "more than once");
  // A compass key list for a compass file, the wheel's for a wheel file.
  EXPECT_INVALID(
      parse_model_spec(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "spokes": 8})", "c.json"),
      "unknown key 'spokes'", "m1, m2, L, b, g, slope");
}

TEST(ModelFile, RimlessWheelRangesAreValidated) {
  TempDir dir;
  const std::string path = dir.file("rw.json");
  auto with = [&](const std::string& body, std::vector<std::string> sets = {}) {
    write_all(path, R"({"kind": "rimless_wheel", )" + body + "}");
    return load_model_spec(path, sets);
  };
  EXPECT_NO_THROW(with(R"("m": 1, "l": 1, "spokes": 8, "g": 9.81, "slope": 0.08)"));
  EXPECT_INVALID(with(R"("m": 0, "l": 1, "spokes": 8)"), "m = 0", "m > 0");
  EXPECT_INVALID(with(R"("m": 1, "l": -1, "spokes": 8)"), "l = -1", "l > 0");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8, "g": 0)"), "g = 0", "g > 0");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8, "slope": -0.1)"), "slope = -0.1",
                 "0 <= slope < pi/2");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8, "slope": 2)"), "slope = 2");
  // --set works per kind: the wheel's keys, an integer for spokes.
  const auto m = with(R"("m": 1, "l": 1, "spokes": 8)", {"slope=0.1", "spokes=12", "l=2"});
  EXPECT_EQ(m.rimless_wheel("test").slope, 0.1);
  EXPECT_EQ(m.rimless_wheel("test").spokes, 12);
  EXPECT_EQ(m.rimless_wheel("test").l, 2.0);
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8)", {"spokes=7.5"}), "--set", "spokes = 7.5",
                 "integer");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8)", {"m1=5"}), "--set", "unknown key 'm1'",
                 "kind rimless_wheel");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8)", {"kind=compass"}), "--set", "kind",
                 "model file");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8)", {"m=-2"}), "m = -2", "m > 0");
  EXPECT_INVALID(with(R"("m": 1, "l": 1, "spokes": 8)", {"l=nan"}), "l", "finite");
}

TEST(ModelFile, ACommandRefusesAnotherKindNamingTheFile) {
  const auto w =
      parse_model_spec(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8})", "rw.json");
  EXPECT_INVALID(w.compass("swc region"), "swc region needs a compass model (kind compass)",
                 "rw.json is kind rimless_wheel");
  EXPECT_INVALID(
      parse_model_json(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8})", "rw.json"),
      "needs a compass model", "rw.json is kind rimless_wheel");
  const auto c = parse_model_spec(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "c.json");
  EXPECT_INVALID(c.rimless_wheel("swc x"), "swc x needs a rimless wheel model",
                 "c.json is kind compass");
}

TEST(ModelFile, RimlessWheelToJsonRoundTrips) {
  RimlessWheelModel w;
  w.m = 0.1 + 0.2;
  w.l = 1.0 / 3.0;
  w.spokes = 7;
  w.g = 9.81;
  w.slope = 0.08;
  const std::string j = to_json(registry::model_spec(w));
  EXPECT_EQ(j, R"({"kind":"rimless_wheel","m":0.30000000000000004,"l":0.3333333333333333,)"
               R"("spokes":7,"g":9.81,"slope":0.08})");
  ModelSpec m = parse_model_spec(j, "to_json");
  const auto& q = m.rimless_wheel("test");
  EXPECT_EQ(q.m, w.m);
  EXPECT_EQ(q.l, w.l);
  EXPECT_EQ(q.spokes, w.spokes);
  EXPECT_EQ(q.g, w.g);
  EXPECT_EQ(q.slope, w.slope);
  EXPECT_EQ(to_json(m), j);
  // The compass form stays without "kind", as every file written before kinds.
  EXPECT_EQ(to_json(registry::model_spec(CompassParams{})), to_json(CompassParams{}));
  EXPECT_EQ(to_json(CompassParams{}),
            R"({"m1":2.0,"m2":1.2,"L":0.4,"b":0.2,"g":9.81,"slope":0.0})");
}

}  // namespace
}  // namespace swc::io
