// swc/io/number.h — the one parser of numbers given as text (command-line values, CSV cells,
// --set overrides, grid specifications). Every command reads numbers through it, so "0.25",
// "+0.25", " 2.5e-1 " mean the same everywhere and "0.25x", "", "nan", "inf", "1e999" are refused
// everywhere.
//
// Accepted: optional blanks (space, tab) around, an optional '+' or '-', then a decimal number
// as std::from_chars(chars_format::general) reads it ("1", "-0.5", ".5", "5.", "2.5e-1"), using
// the whole text. Hexadecimal floats and locale-dependent forms are not accepted. A number whose
// magnitude overflows a double is refused; one that underflows becomes the nearest double (0 or a
// subnormal, as from_chars gives it). "nan", "inf" and "infinity" (any case) are read only when
// the caller allows non-finite values.
//
//   double b = io::parse_number("0.25", "--set b");         // 0.25
//   io::parse_number("0.25x", "--set b");  // throws "--set b = '0.25x' is invalid: expected a
//                                          //         finite number"
//   long n = io::parse_count("41", "--grid qd1 N", 1, 10'000'000);
#pragma once

#include <optional>
#include <string_view>

namespace swc::io {

/// text as a double (see the top), or nullopt. Non-finite spellings only if allow_nonfinite.
std::optional<double> to_double(std::string_view text, bool allow_nonfinite = false);

/// text as a finite double; otherwise throws swc::InvalidArgument
/// "<what> = '<text>' is invalid: expected <expected>".
double parse_number(std::string_view text, std::string_view what,
                    std::string_view expected = "a finite number");

/// text as an integer lo <= n <= hi, written as an integer ("41", "+41", also "4.1e1" = 41, not
/// "41.5"); otherwise throws swc::InvalidArgument naming what, the text and the range.
long parse_count(std::string_view text, std::string_view what, long lo, long hi);

}  // namespace swc::io
