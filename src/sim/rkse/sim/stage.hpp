// Stage files (TOML): the composed servo of your own stage, for `rkse design --emit-c FILE.h
// --stage STAGE.toml` (docs/target.md "Your own stage"; example: scenarios/stage_example.toml).
// Sections [servo] [plant] [encoder] [estimator] [imp] [accel_dob] [position_dob]; every key
// is optional (default: the paper's stage, design::ServoSpec{}). Loaded with the scenario files'
// machinery (toml_keys.hpp): unknown keys, wrong types, non-finite or out-of-range values, a DOB
// section of the other experiment, and the design's own refusals (design::design_servo) are a
// ScenarioError "<file>:<line>: key '<section.key>' = <value>: <reason>" naming the key the value
// came from ("(default)" for one not given).
#pragma once
#include <string>
#include <string_view>

#include "rkse/design/control.hpp"

namespace rkse::sim {

/// The servo a stage file describes, designed.
design::ServoDesign design_stage_file(const std::string& path);
/// Same, from text; `source_name` stands for the file name in messages.
design::ServoDesign design_stage_string(std::string_view toml_text, const std::string& source_name = "<string>");

}  // namespace rkse::sim
