#pragma once
// Synthetic test records (`icarus synth`): simulate a case, read it through a record's
// sensors at the record's sample times, and corrupt it the way record.yaml asks:
// white noise of each channel's sigma, a bias, dropouts (empty cells) and spikes.
// Same inputs and seed, same bytes.
#include <cstdint>
#include <string>

#include "fit/record.hpp"
#include "sim/model.hpp"
#include "sim/params.hpp"

namespace icarus::fit {

struct SynthRequest {
  std::uint64_t seed = 1;
  double time_offset_s = 0.0;  // the record clock's lag (nuisance truth)
  bool noise = true;           // false: the exact model values (noise-free record)
};

// template_record: a record (its time base and sampled cells are copied) or a channel
// spec (its sampling grids are used). Returns a complete record: channels, events
// with synthetic times, telemetry.
TestRecord synthesize(const TestRecord& template_record, const Model& model, const ParameterSet& p,
                      const SynthRequest& req);

// Writes DIR/record.yaml and DIR/telemetry.csv into a temporary folder next to DIR and
// renames it into place, so DIR is never half-written. case_path is written relative
// to DIR. provenance lands under the record's `synth:` key (free form, key: value).
void write_record(const TestRecord& rec, const std::string& dir,
                  const std::vector<std::pair<std::string, std::string>>& provenance);

}  // namespace icarus::fit
