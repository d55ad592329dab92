// Model files of kind five_link (io/model_file.h): every FiveLinkParams member a key, all optional
// with the issue's defaults, --set per key, every bad key and value named.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/expect_invalid.h"
#include "io/temp_dir.h"
#include "swc/core/error.h"
#include "swc/io/model_file.h"
#include "swc/registry/load_model.h"

namespace swc::io {
namespace {

using registry::load_model_spec;
using registry::parse_model_spec;
using swc::testing::TempDir;
using swc::testing::write_all;

// The chosen defaults as issue 12 lists them (not read from FiveLinkParams).
struct Named {
  const char* key;
  double value;
};
constexpr Named kIssueDefaults[] = {{"r0", 0.4},   {"m_h", 1.0},  {"m_t", 3.0},   {"c", 0.2},
                                    {"I_t", 0.04}, {"m_u", 0.8},  {"b_u", 0.1},   {"I_u", 0.004},
                                    {"m_l", 0.4},  {"d_l", 0.15}, {"I_l", 0.002}, {"k_l", 2000.},
                                    {"c_l", 0.0},  {"mu", 0.7},   {"g", 9.81},    {"slope", 0.0}};

TEST(FiveLinkModelFile, KindAloneGivesTheIssueDefaults) {
  const ModelSpec m = parse_model_spec(R"({"kind": "five_link"})", "s.json");
  ASSERT_EQ(m.kind(), ModelKind::FiveLink);
  EXPECT_STREQ(to_string(m.kind()), "five_link");
  const FiveLinkParams& p = m.five_link("test");
  for (const auto& [key, v] : kIssueDefaults) EXPECT_EQ(*p.find(key), v) << key;
  EXPECT_NO_THROW(m.validate());
}

TEST(FiveLinkModelFile, EveryKeyIsReadAndEveryKeyCanBeSet) {
  // Each key given a distinct value in the file, then each overridden by --set.
  std::string body = R"({"kind": "five_link")";
  for (int i = 0; i < FiveLinkParams::kCount; ++i)
    body += std::string(", \"") + FiveLinkParams::kNames[i] + "\": " + std::to_string(i + 1);
  body += "}";
  ModelSpec m = parse_model_spec(body, "s.json");
  for (int i = 0; i < FiveLinkParams::kCount; ++i)
    EXPECT_EQ(*m.five_link("t").find(FiveLinkParams::kNames[i]), i + 1)
        << FiveLinkParams::kNames[i];
  for (int i = 0; i < FiveLinkParams::kCount; ++i)
    apply_override(m, std::string(FiveLinkParams::kNames[i]) + "=" + std::to_string(0.5 * i));
  for (int i = 0; i < FiveLinkParams::kCount; ++i)
    EXPECT_EQ(*m.five_link("t").find(FiveLinkParams::kNames[i]), 0.5 * i)
        << FiveLinkParams::kNames[i];
}

TEST(FiveLinkModelFile, SetChangesOneParameterAndIsValidated) {
  TempDir dir;
  const std::string path = dir.file("skipper.json");
  write_all(path, R"({"kind": "five_link", "m_t": 3})");
  const ModelSpec m = load_model_spec(path, {"m_t=4"});
  EXPECT_EQ(m.five_link("t").m_t, 4.0);
  EXPECT_EQ(m.five_link("t").m_h, 1.0);  // the others keep their defaults
  EXPECT_INVALID(load_model_spec(path, {"m_l=0"}), "m_l = 0", "m_l > 0");
  EXPECT_INVALID(load_model_spec(path, {"k_l=-1"}), "k_l = -1", "k_l >= 0");
  EXPECT_INVALID(load_model_spec(path, {"slope=1"}), "slope = 1", "|slope| < pi/4");
  EXPECT_INVALID(load_model_spec(path, {"mu=nan"}), "--set", "mu", "finite");
  EXPECT_INVALID(load_model_spec(path, {"m1=5"}), "--set", "unknown key 'm1' for kind five_link",
                 "r0, m_h, m_t, c, I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope");
  EXPECT_INVALID(load_model_spec(path, {"kind=compass"}), "--set", "kind", "model file");
}

TEST(FiveLinkModelFile, BadKeysAndValuesAreNamed) {
  auto spec = [](const std::string& rest) {
    return parse_model_spec(R"({"kind": "five_link", )" + rest + "}", "s.json");
  };
  EXPECT_INVALID(spec(R"("L": 1)"), "s.json", "unknown key 'L' for kind five_link", "r0, m_h, m_t");
  EXPECT_INVALID(spec(R"("M_t": 1)"), "unknown key 'M_t'");  // case-sensitive
  EXPECT_INVALID(spec(R"("m_t": "3")"), "s.json", "m_t must be a number", "\"3\"");
  EXPECT_INVALID(spec(R"("m_t": 3, "m_t": 4)"), "'m_t'", "more than once");
  auto valid = [&](const std::string& rest) { spec(rest).validate(); };
  EXPECT_INVALID(valid(R"("r0": 0)"), "r0 = 0", "r0 > 0");
  EXPECT_INVALID(valid(R"("m_t": -1)"), "m_t = -1", "m_t >= 0");
  EXPECT_INVALID(valid(R"("I_t": 0, "m_t": 0)"), "I_t", "I_t + m_t c^2 > 0");
  EXPECT_INVALID(valid(R"("g": 0)"), "g = 0", "g > 0");
  EXPECT_INVALID(valid(R"("mu": 0)"), "mu = 0", "mu > 0");
  EXPECT_INVALID(valid(R"("c_l": -0.5)"), "c_l = -0.5", "c_l >= 0");
}

TEST(FiveLinkModelFile, ToJsonRoundTripsAndOtherCommandsAreRefused) {
  FiveLinkParams p;
  p.m_t = 0.1 + 0.2;
  p.I_t = 1.0 / 3.0;
  p.slope = -0.05;
  const std::string j = to_json(p);
  EXPECT_EQ(j.rfind(R"({"kind":"five_link","r0":)", 0), 0u) << j;
  const ModelSpec m = parse_model_spec(j, "to_json");
  for (int i = 0; i < FiveLinkParams::kCount; ++i)
    EXPECT_EQ(*m.five_link("t").find(FiveLinkParams::kNames[i]), *p.find(FiveLinkParams::kNames[i]))
        << FiveLinkParams::kNames[i];
  EXPECT_EQ(to_json(m), j);
  EXPECT_INVALID(m.compass("swc region"), "swc region needs a compass model (kind compass)",
                 "to_json is kind five_link");
  EXPECT_INVALID(m.rimless_wheel("swc x"), "needs a rimless wheel model");
  const auto c = parse_model_spec(R"({"m1": 2, "m2": 1.2, "L": 0.4, "b": 0.2})", "c.json");
  EXPECT_INVALID(c.five_link("swc x"), "swc x needs a five-link model (kind five_link)",
                 "c.json is kind compass");
  EXPECT_INVALID(parse_model_spec(R"({"kind": "biped"})", "k.json"),
                 "expected one of compass, rimless_wheel, five_link");
}

}  // namespace
}  // namespace swc::io
