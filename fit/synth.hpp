#pragma once
// Synthetic test records (`icarus synth`): simulate a case, read it through a record's
// sensors at the record's sample times, and corrupt it the way record.yaml asks:
// white noise of each channel's sigma, a bias, dropouts (empty cells) and spikes.
// Same inputs and seed, same bytes.
#include <cstdint>
#include <string>

#include "fit/files.hpp"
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

// The files of a record folder DIR: record.yaml (case_path written relative to DIR,
// provenance under its `synth:` key, free form key: value) and telemetry.csv.
FileList record_files(const TestRecord& rec, const std::string& dir,
                      const std::vector<std::pair<std::string, std::string>>& provenance);
// Claims DIR for `synth` and publishes record_files() there (fit/files.hpp: never
// half-written, never replacing a folder that is not an earlier synth output).
void write_record(const TestRecord& rec, const std::string& dir,
                  const std::vector<std::pair<std::string, std::string>>& provenance);

}  // namespace icarus::fit
