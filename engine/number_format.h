// Numbers as text, in one place: the tables of every command, the HUD of `beams tune`, the
// labels of the images, messages, JSON and scene files all format through these.
//   FormatFixed        a table column: a fixed number of decimals for its unit ("12.30")
//   FormatSignificant  a message or a label: %g-like ("0.000343", "739.2", "1.5e+07")
//   FormatJson         JSON and CSV: the shortest text that reads back to the same double
//   RoundSignificant   a unit conversion rounded so that files do not hold 113.09999999999998
//   FormatPrintf       one number through a printf format with a unit ("%+.3f deg", "%g mW")
#pragma once

#include <string>

namespace beams {

// fixed decimals; a value that rounds to zero prints without a sign ("0.00", never
// "-0.00"); non-finite values print as "nan", "inf", "-inf".
std::string FormatFixed(double v, int decimals);
// `digits` significant digits, trailing zeros dropped (printf %.*g); -0 prints as 0.
std::string FormatSignificant(double v, int digits = 6);
// the shortest text that reads back to exactly v (std::to_chars); "null" when not finite.
std::string FormatJson(double v);
// v rounded to `digits` significant digits.
double RoundSignificant(double v, int digits = 12);
// `format` holds exactly one floating-point conversion (%f, %e, %g with flags, width and
// precision) and any plain text around it.
std::string FormatPrintf(const char* format, double v);

}  // namespace beams
