// What every benchmark does before it times anything: check its results
// against an independent evaluation, and stop with one line saying what
// differed (exit status 1), so no figure is ever printed for a wrong result.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/kp/catalog.h"

namespace kpe_bench {

[[noreturn]] inline void fail_check(const char* bench, const std::string& what) {
  std::fprintf(stderr, "%s: check failed: %s\n", bench, what.c_str());
  std::exit(1);
}

// The first cell where two [rows, 392] class arrays differ, as "row R
// (phrase): A, expected E"; empty when they are equal. `first_row` numbers
// the rows in the message.
inline std::string first_class_difference(const kpe::Catalog& catalog, const int8_t* expected,
                                          const int8_t* actual, int64_t rows, int64_t first_row = 0) {
  for (int64_t r = 0; r < rows; ++r)
    for (int c = 0; c < kpe::kNumPhrases; ++c) {
      const int64_t at = r * kpe::kNumPhrases + c;
      if (expected[at] != actual[at])
        return "row " + std::to_string(first_row + r) + " (" + catalog[c].id() + "): class " +
               std::to_string(actual[at]) + ", expected " + std::to_string(expected[at]);
    }
  return {};
}

}  // namespace kpe_bench
