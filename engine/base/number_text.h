// Numbers from a file or an option in error lines: short, whatever their
// magnitude (std::to_string of 1e300 writes 301 digits, of 1e-320 "0.000000").
#pragma once

#include <string>

namespace kpe {

// %g with 6 significant digits: "29.97", "1e-320", "inf", "nan".
std::string number_text(double value);

// A count held in a double (a resampled length, a declared size): whole
// below 1e15 ("3000001"), else as number_text ("3e+301").
std::string count_text(double value);

}  // namespace kpe
