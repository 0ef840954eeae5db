#include "host/cli/criterion_options.h"

namespace kpe::cli {

void add_criterion_options(CLI::App* sub, CriterionOptions& o, Criterion fallback, const std::string& effect) {
  o.criterion = std::string(criterion_id(fallback));
  sub->add_option("--criterion", o.criterion,
                  "which runs count: sign (the paper's), amplitude (also a size) or adaptive (a size relative to "
                  "the motion's own; default " + o.criterion + ")" + (effect.empty() ? "" : ": " + effect))
      ->check(CLI::IsMember({"sign", "amplitude", "adaptive"}));
  sub->add_option("--min-amplitude", o.min_amplitude,
                  "TYPE=VALUE: the minimum amplitude of a phrase type in metres (radians for lap) for every body, "
                  "instead of the default scaled by the body's height; repeatable")
      ->allow_extra_args(false);  // one TYPE=VALUE per --min-amplitude, not the input after it
}

CriterionSettings criterion_settings(const CriterionOptions& o, int min_run) {
  CriterionSettings settings{criterion_from_id(o.criterion), min_run, {}};
  for (const std::string& text : o.min_amplitude) parse_min_amplitude(text, settings);
  return settings;
}

}  // namespace kpe::cli
