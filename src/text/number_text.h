#pragma once
// Numbers as text (internal), one style per quantity, on {fmt}. Every message, table, report
// and file of the library that writes a number in prose goes through these (JSON and CSV values
// are written at full precision elsewhere: nlohmann's and Shortest's round-trip text).

#include <string>

namespace holdfast::text {

/// `v` with `decimals` decimals ("61.70"); a value that rounds to zero is "0.00", never "-0.00".
std::string Fixed(double v, int decimals);

/// `v` with `digits` significant digits, printf's %g ("0.0125", "1.5e+06").
std::string Significant(double v, int digits);

/// The shortest text that reads back as `v`, fixed or scientific whichever is shorter ("0.1",
/// "1e-04", "1e+06", "nan", "inf", "-inf").
std::string Shortest(double v);

/// An integer below 1e7 without decimals ("100000", "-0"), else Shortest ("0.05", "12345678.9",
/// "1e+09", "1e-04", "nan" whatever its sign, "inf", "-inf"). The numbers of the input files' error
/// messages (the instance parser's bounds and the values it rejects).
std::string Compact(double v);

/// A fraction as a percentage with `decimals` decimals: 0.617 -> "61.7 %".
std::string Percent(double fraction, int decimals = 1);

/// A length in metres as millimetres to three significant digits: 0.0125 -> "12.5 mm".
std::string Millimetres(double metres);

/// An angle in radians as degrees to four significant digits: pi / 4 -> "45 deg".
std::string Degrees(double radians);

}  // namespace holdfast::text
