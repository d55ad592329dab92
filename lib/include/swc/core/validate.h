// swc/core/validate.h — one way to reject bad user input.
//
// Every message has the form
//   "<name> = <value> is invalid: expected <what>"
// so that a user can see which parameter, what was given and what is wanted.
#pragma once

#include <string>
#include <string_view>

namespace swc {

/// Upper bounds on the size of one command's work, so that what could not finish or fit in memory
/// is refused before it starts (the message states the bound).
inline constexpr double kMaxGridPoints = 1e7;  ///< initial states (or runs) of one grid
inline constexpr double kMaxSamples = 1e7;     ///< recorded samples of one run: t_end / dt

/// Formats a double in the shortest form that round-trips ("0.1", not "0.10000000000000001";
/// "nan"/"inf" spelled out).
std::string format_double(double v);

/// Throws swc::InvalidArgument("<name> = <value> is invalid: expected <expected>") unless ok.
void require(bool ok, std::string_view name, double value, std::string_view expected);

/// Throws unless v is finite.
void require_finite(std::string_view name, double v);

}  // namespace swc
