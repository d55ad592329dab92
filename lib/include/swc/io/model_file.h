// swc/io/model_file.h — compass model parameters from a JSON file and --set overrides.
//
// File format: one JSON object whose keys are exactly the fields of CompassParams, all numbers:
//   {"m1": 5, "m2": 1.2, "L": 0.4, "b": 0.2, "g": 9.81, "slope": 0}
//   m1, m2 [kg], L, b [m]   required;
//   g [m/s^2], slope [rad]  optional, default 9.81 and 0.
// Keys are case-sensitive. Unknown keys, duplicate keys and non-number values are rejected.
//
// Overrides: "KEY=VALUE" with KEY one of the six names and VALUE a finite number as io/number.h
// reads it ("0.25", "+2.5e-1", " 0.25"; not "0.25x", "nan", "inf", "1e400").
//
// Every rejection throws swc::InvalidArgument naming the source (file name or "--set"), the key
// and what was expected; malformed JSON gives the parser's line and column.
//
//   CompassParams p = io::load_model("data/models/fig5.json", {"b=0.25"});  // read, set, validate
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "swc/models/compass.h"

namespace swc::io {

/// Parses the JSON text of a model; `source` names it in error messages. Does not validate the
/// ranges (see load_model).
CompassParams parse_model_json(std::string_view text, std::string_view source);

/// Reads and parses the model file at `path` (no range validation).
CompassParams read_model_file(const std::string& path);

/// Applies one "KEY=VALUE" override to p.
void apply_override(CompassParams& p, std::string_view assignment);

/// read_model_file(path), then every override in order, then CompassParams::validate().
CompassParams load_model(const std::string& path, const std::vector<std::string>& overrides);

/// The model as a one-line JSON object with all six keys, numbers round-trip exact; parsing it
/// with parse_model_json gives back p.
std::string to_json(const CompassParams& p);

}  // namespace swc::io
