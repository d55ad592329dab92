// A model kind from outside lib/src/registry/kinds/ (registry::register_kind): a toy kind with
// its own value type and reader (io/model_reader.h) is read through registry::load_model_spec,
// takes --set, refuses bad keys and values with the messages every kind gives, writes its JSON
// form, and is named by the accessors' wrong-kind messages; io/model_file.h names it nowhere.
// Also: the flat built-in kinds' readers against the messages and JSON forms they had before the
// readers moved into the registrations (bytes as the binary before printed them; the tree's:
// tests/io/tree_model_file_test.cc).
#include "swc/io/model_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/io/model_file.h"
#include "swc/registry/load_model.h"
#include "swc/registry/registry.h"

namespace swc::testing {

/// The toy kind's model: a spring of stiffness k, damping c and n coils.
struct ToyModel {
  double k = 1.0;  ///< > 0
  double c = 0.0;  ///< >= 0
  int n = 3;       ///< an integer >= 1
  void validate() const {
    require(k > 0.0, "k", k, "k > 0");
    require(c >= 0.0, "c", c, "c >= 0");
  }
};

}  // namespace swc::testing

namespace swc::io {
template <>
struct ModelValue<testing::ToyModel> {
  static constexpr const char* kind = "toy";
  static constexpr const char* noun = "toy spring";
};
}  // namespace swc::io

namespace swc::registry {
namespace {

using swc::testing::invalid_message;
using swc::testing::TempDir;
using swc::testing::ToyModel;
using swc::testing::write_all;

Kind toy_kind() {
  io::NumberModel<ToyModel> m;
  const auto set_n = [](ToyModel& t, double v, const std::string& where) {
    if (!(v == std::floor(v) && v >= 1.0 && v <= 100.0))
      throw InvalidArgument(where + "n = " + format_double(v) +
                            " is invalid: expected an integer 1 <= n <= 100");
    t.n = static_cast<int>(v);
  };
  m.keys = {{"k", &ToyModel::k},
            {"c", &ToyModel::c},
            {"n", [](const ToyModel& t) { return double(t.n); }, set_n, /*integer=*/true}};
  m.required = {"k"};
  Kind k;
  k.name = "toy";
  k.summary = "a toy spring (tests/registry/model_reader_test.cc)";
  k.reader = io::number_model_reader(std::move(m));
  k.state_names = [](const io::ModelSpec&) { return std::vector<std::string>{"x", "v"}; };
  return k;
}

/// The toy kind, registered for one test.
class ToyKind {
 public:
  ToyKind() { register_kind(toy_kind()); }
  ~ToyKind() { unregister_kind("toy"); }
  ToyKind(const ToyKind&) = delete;
  ToyKind& operator=(const ToyKind&) = delete;
};

TEST(ModelReader, AKindRegisteredAtRunTimeReadsItsFileWithOverrides) {
  const ToyKind toy;
  TempDir dir;
  const std::string path = dir.file("toy.json");
  write_all(path, R"({"kind": "toy", "k": 2.5, "n": 4})");
  const io::ModelSpec m = load_model_spec(path, {"c=0.5", "n=5", "k=3"});
  EXPECT_EQ(m.kind_name(), "toy");
  EXPECT_EQ(m.kind(), io::ModelKind::Other);
  EXPECT_EQ(&kind_of(m), find_kind("toy"));
  const ToyModel& t = m.as<ToyModel>("test");
  EXPECT_EQ(t.k, 3.0);
  EXPECT_EQ(t.c, 0.5);
  EXPECT_EQ(t.n, 5);
  EXPECT_EQ(m.key_list(), "k, c, n");
  const std::string line = io::to_json(m);
  EXPECT_EQ(line, R"({"kind":"toy","k":3.0,"c":0.5,"n":5})");
  EXPECT_EQ(io::to_json(parse_model_spec(line, "line")), line);
  // Defaults: the keys a file leaves out keep ToyModel{}'s values.
  const io::ModelSpec ds = parse_model_spec(R"({"kind": "toy", "k": 2})", "d");
  const ToyModel& d = ds.as<ToyModel>("test");
  EXPECT_EQ(d.c, 0.0);
  EXPECT_EQ(d.n, 3);
  EXPECT_EQ(registry::model_spec(ToyModel{}).kind_name(), "toy");
}

TEST(ModelReader, TheToyKindsBadInputIsNamedAsEveryKindsIs) {
  const ToyKind toy;
  const auto parse = [](const std::string& body) { return parse_model_spec(body, "toy.json"); };
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toy", "k": 1, "m": 2})"); }),
            "model file 'toy.json': unknown key 'm' for kind toy (expected one of k, c, n)");
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toy", "k": "1"})"); }),
            "model file 'toy.json': k must be a number, got \"1\"");
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toy", "c": 1})"); }),
            "model file 'toy.json': missing required key 'k' for kind toy (required: k; "
            "optional: c = 0, n = 3)");
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toy", "k": 1, "n": 2.5})"); }),
            "model file 'toy.json': n = 2.5 is invalid: expected an integer 1 <= n <= 100");
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toy", "k": 1, "k": 2})"); }),
            "model file 'toy.json': key 'k' appears more than once");
  // The kind list of messages: the built-in kinds in their order, then the toy.
  EXPECT_EQ(invalid_message([&] { parse(R"({"kind": "toys"})"); }),
            "model file 'toy.json': kind = \"toys\" is invalid: expected one of compass, "
            "rimless_wheel, five_link, tree, toy");
  io::ModelSpec m = parse(R"({"kind": "toy", "k": 1})");
  EXPECT_EQ(invalid_message([&] { io::apply_override(m, "q=1"); }),
            "--set: unknown key 'q' for kind toy (expected one of k, c, n)");
  EXPECT_EQ(invalid_message([&] { io::apply_override(m, "n=0"); }),
            "--set n = 0 is invalid: expected an integer 1 <= n <= 100");
  EXPECT_EQ(invalid_message([&] { io::apply_override(m, "k=x"); }),
            "--set k=x: k = 'x' is invalid: expected a finite number");
  EXPECT_EQ(invalid_message([&] { io::apply_override(m, "kind=compass"); }),
            "--set kind=compass: the kind is set by the model file, not by --set (expected KEY one "
            "of k, c, n)");
  EXPECT_EQ(invalid_message([&] { io::apply_override(m, "k"); }),
            "--set 'k' is invalid: expected KEY=VALUE with KEY one of k, c, n");
  EXPECT_EQ(m.as<ToyModel>("t").n, 3) << "a rejected override leaves the model as it was";
  io::apply_override(m, "k=-1");
  EXPECT_EQ(invalid_message([&] { m.validate(); }), "k = -1 is invalid: expected k > 0");
  // The wrong kind, both ways.
  EXPECT_EQ(invalid_message([&] { (void)m.compass("swc region"); }),
            "swc region needs a compass model (kind compass); toy.json is kind toy");
  const io::ModelSpec c = parse_model_spec(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "c.json");
  EXPECT_EQ(invalid_message([&] { (void)c.as<ToyModel>("swc toy"); }),
            "swc toy needs a toy spring model (kind toy); c.json is kind compass");
}

TEST(ModelReader, RegistrationIsCheckedAndUndone) {
  const std::size_t built_in = kinds().size();
  {
    const ToyKind toy;
    EXPECT_NE(find_kind("toy"), nullptr);
    EXPECT_INVALID(register_kind(toy_kind()), "model kind 'toy' is registered twice");
  }
  EXPECT_EQ(find_kind("toy"), nullptr);
  EXPECT_EQ(kinds().size(), built_in);
  EXPECT_EQ(invalid_message([] { parse_model_spec(R"({"kind": "toy", "k": 1})", "t.json"); }),
            "model file 't.json': kind = \"toy\" is invalid: expected one of compass, "
            "rimless_wheel, five_link, tree");
  Kind no_reader = toy_kind();
  no_reader.reader = nullptr;
  EXPECT_INVALID(register_kind(no_reader), "model kind 'toy' has no model file reader");
  Kind misnamed = toy_kind();
  misnamed.name = "spring";
  EXPECT_INVALID(register_kind(misnamed), "model kind 'spring' has the reader of kind 'toy'");
  EXPECT_INVALID(unregister_kind("compass"), "model kind 'compass' was not added by register_kind");
  EXPECT_INVALID(unregister_kind("toy"), "model kind 'toy' was not added by register_kind");
  EXPECT_EQ(kinds().size(), built_in);
}

// The built-in kinds' readers, now in their registrations, give the messages and the JSON forms
// the binary before this change gave (the strings are its output, byte for byte).
TEST(ModelReader, BuiltInReadersKeepTheirMessages) {
  const auto message = [](const std::string& body) {
    return invalid_message([&] { parse_model_spec(body, "x.json"); });
  };
  EXPECT_EQ(message(R"({"m2": 1.2, "L": 0.4, "b": 0.2})"),
            "model file 'x.json': missing required key 'm1' (required: m1, m2, L, b; optional: g "
            "= 9.81, slope = 0)");
  EXPECT_EQ(message(R"({"kind": "rimless_wheel", "m": 1, "l": 1})"),
            "model file 'x.json': missing required key 'spokes' for kind rimless_wheel "
            "(required: m, l, spokes; optional: g = 9.81, slope = 0)");
  EXPECT_EQ(message(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2, "spokes": 8})"),
            "model file 'x.json': unknown key 'spokes' (expected one of m1, m2, L, b, g, slope)");
  EXPECT_EQ(message(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 1e12})"),
            "model file 'x.json': spokes = 1e+12 is invalid: expected an integer 3 <= spokes <= "
            "1000");
  EXPECT_EQ(message(R"({"kind": "five_link", "L": 1})"),
            "model file 'x.json': unknown key 'L' for kind five_link (expected one of r0, m_h, "
            "m_t, c, I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope)");
  EXPECT_EQ(message(R"({"kind": 3, "m1": 2})"),
            "model file 'x.json': kind must be a string (one of compass, rimless_wheel, "
            "five_link, tree), got 3");
  EXPECT_EQ(message("[1, 2]"),
            "model file 'x.json': expected a JSON object {\"m1\": ..., ...}, got a array");
  io::ModelSpec w =
      parse_model_spec(R"({"kind": "rimless_wheel", "m": 1, "l": 1, "spokes": 8})", "rw.json");
  EXPECT_EQ(invalid_message([&] { io::apply_override(w, "spokes=7.5"); }),
            "--set spokes = 7.5 is invalid: expected an integer 3 <= spokes <= 1000");
  EXPECT_EQ(invalid_message([&] { io::apply_override(w, "m1=5"); }),
            "--set: unknown key 'm1' for kind rimless_wheel (expected one of m, l, spokes, g, "
            "slope)");
  io::apply_override(w, "spokes=10");
  EXPECT_EQ(io::to_json(w), R"({"kind":"rimless_wheel","m":1.0,"l":1.0,"spokes":10,"g":9.81,)"
                            R"("slope":0.0})");
}

}  // namespace
}  // namespace swc::registry
