// KPG results for readers: a table for the terminal, JSON (score and every
// sample), CSV of the samples and one Markdown row of headline numbers.
#pragma once

#include <string>

#include "host/hdf5/atomic_output.h"  // write_text_output, for the reports
#include "host/kpg/kpg_eval_run.h"

namespace kpe {

std::string kpg_report_json(const KpgEvalResult& result);  // pretty-printed, newline-terminated
std::string kpg_samples_csv(const KpgEvalResult& result);
// "| accuracy | amplitude accuracy | 95% interval | activity | evaluated | not evaluated |" with
// its header lines.
std::string kpg_markdown_row(const KpgEvalResult& result);
std::string kpg_table(const KpgEvalResult& result);

}  // namespace kpe
