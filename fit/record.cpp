#include "fit/record.hpp"

#include "sim/config/loader.hpp"

#include "fit/files.hpp"

#include "fit/csv_parser.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <set>

#include "sim/core/units.hpp"
#include "sim/components/seat_man_dynamics.hpp"

namespace icarus::fit {

namespace {
// Resource guards of a test record (docs/fitting.md, "Limits"): two million rows is
// 11 minutes at 3 kHz; with its model prediction a fit holds a few times its size.
constexpr std::size_t max_telemetry_rows = 2'000'000;
constexpr std::uintmax_t max_telemetry_bytes = 512ull << 20;
}  // namespace

namespace fs = std::filesystem;
using config::ErrorList;
using config::MapReader;

const char* to_string(ObservationKind k) {
  switch (k) {
    case ObservationKind::peak: return "peak";
    case ObservationKind::min: return "min";
    case ObservationKind::at_event: return "at_event";
    case ObservationKind::mean: return "mean";
  }
  return "?";
}

const char* to_string(RecordKind k) {
  switch (k) {
    case RecordKind::sled: return "sled";
    case RecordKind::flight: return "flight";
    case RecordKind::drop: return "drop";
    case RecordKind::stand: return "stand";
  }
  return "?";
}

int TestRecord::box_channel(const std::string& box) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (!box.empty() && channels[i].sensor.box == box) return static_cast<int>(i);
  return -1;
}

int TestRecord::channel_index(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

// A vector quantity a box of sensors reads in its own axes (mounting_deg, magnitude).
bool box_quantity(Quantity q) {
  return q == Quantity::specific_force || q == Quantity::angular_rate || q == Quantity::angular_acceleration;
}

int parse_axis(Quantity q, const std::string& s) {
  static const char* vec[] = {"x", "y", "z"};
  static const char* ang[] = {"psi", "theta", "phi"};
  const char** names = q == Quantity::attitude ? ang : vec;
  for (int i = 0; i < 3; ++i)
    if (s == names[i]) return i;
  if (s == "magnitude" && box_quantity(q)) return SensorSpec::magnitude;
  return -1;
}

ChannelSpec read_channel(const std::string& name, MapReader r, const ModelNames& names) {
  ChannelSpec c;
  c.name = name;
  const std::string qs = r.string("quantity");
  const auto q = parse_quantity(qs);
  if (!q) {
    if (!qs.empty()) r.error("quantity", fmt::format("unknown quantity '{}' (one of: {})", qs, quantity_names()));
    r.finish();
    return c;
  }
  c.sensor.quantity = *q;
  if (*q == Quantity::line_tension) {
    c.sensor.body = r.string("line");
    if (!c.sensor.body.empty() && !names.is_line(c.sensor.body))
      r.error("line", fmt::format("the model has no line '{}' (its lines: {})", c.sensor.body, names.line_names()));
  } else {
    c.sensor.body = r.string("body");
    const std::string& b = c.sensor.body;
    const bool rotational = *q == Quantity::angular_rate || *q == Quantity::angular_acceleration ||
                            *q == Quantity::attitude;
    if (!b.empty() && !names.is_rigid_body(b) && !names.is_particle(b))
      r.error("body", fmt::format("the model has no body '{}' (its bodies: {})", b, names.body_names()));
    else if (!b.empty() && names.is_particle(b) && (rotational || *q == Quantity::specific_force))
      r.error("body", fmt::format("'{}' is a point mass: it has no {} in the model", b, to_string(*q)));
    const bool baro = *q == Quantity::pressure_altitude || *q == Quantity::vertical_speed;
    const std::string ax = baro ? std::string("z") : r.string("axis");
    if (baro && r.has("axis")) r.error("axis", fmt::format("a {} has no axis: it is a scalar", to_string(*q)));
    if (baro) {
      // a static port reading p + C qbar: |C| up to 1 (a port facing the flow reads the
      // total pressure at C = 1)
      c.sensor.static_pressure_error = r.number_or("static_pressure_error", 0.0, config::between(-1.0, 1.0));
      if (c.sensor.static_pressure_error != 0.0 && names.is_particle(b))
        r.error("static_pressure_error",
                fmt::format("'{}' is a point mass: the model gives its port no airspeed; use a rigid body", b));
    }
    c.sensor.axis = parse_axis(*q, ax);
    if (!ax.empty() && c.sensor.axis < 0)
      r.error("axis", *q == Quantity::attitude ? "expected psi, theta or phi"
                      : box_quantity(*q)       ? "expected x, y, z or magnitude"
                                               : "expected x, y or z");
    if (auto m = r.optional_map("mounting_deg")) {
      // the sensor box's axes from the body's (modified Euler, as sec. III.B)
      c.sensor.mounting_deg = Vec3(m->number_or("psi", 0.0, config::between(-360, 360)),
                                   m->number_or("theta", 0.0, config::between(-90, 90)),
                                   m->number_or("phi", 0.0, config::between(-360, 360)));
      m->finish();
      if (!box_quantity(*q))
        r.error("mounting_deg", fmt::format("a {} is not read in a sensor box's axes (specific_force, angular_rate "
                                            "and angular_acceleration are)", to_string(*q)));
    }
    if (r.has("box")) {  // the box it is in: a fit may free its mounting (mount.BOX.psi ...)
      c.sensor.box = r.string("box");
      if (c.sensor.box.empty() || c.sensor.box.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        r.error("box", fmt::format("'{}' is not a box name: lower-case letters, digits and _", c.sensor.box));
      else if (!box_quantity(*q))
        r.error("box", fmt::format("a {} is not read in a sensor box's axes", to_string(*q)));
    }
    if (r.has("location_ft")) {
      c.sensor.location_ft = r.vec3("location_ft");
      if (rotational) r.error("location_ft", "a rotational quantity is the same at every point of a body");
      else if (names.is_particle(b) && c.sensor.location_ft.squaredNorm() > 0.0)
        r.error("location_ft", fmt::format("'{}' is a point mass: the sensor is at its centre", b));
    }
    if (*q == Quantity::position || *q == Quantity::velocity) {
      const std::string frame = r.string_or("frame", "earth");
      if (frame == "carrier") c.sensor.relative_to_carrier = true;
      else if (frame != "earth") r.error("frame", "expected earth or carrier");
      if (frame == "carrier" && *q == Quantity::velocity)
        r.error("frame", "velocity relative to the carrier is not modelled; use frame: earth");
    }
  }
  c.unit = r.string("unit");
  if (const auto u = find_unit(*q, c.unit)) c.to_model = u->to_model;
  else if (!c.unit.empty())
    r.error("unit", fmt::format("unknown unit '{}' for {} (one of: {})", c.unit, qs, unit_names(*q)));
  c.sigma = r.number("sigma", config::Range{0.0, 1e9, true, false});
  // a sensor's anti-aliasing corner; the model is resolved every tau/4 under it
  c.lowpass_hz = r.number_or("lowpass_hz", 0.0, config::between(0.0, 1e5));
  // or the same first-order lag given by its time constant (a barometric sensor's lag)
  if (r.has("lag_s")) {
    const double tau = r.number("lag_s", config::Range{0.0, 1e4, true, true});
    if (r.has("lowpass_hz")) r.error("lag_s", "give lag_s or lowpass_hz, not both: they are one first-order filter");
    else if (tau > 0.0) c.lowpass_hz = 1.0 / (2.0 * 3.14159265358979323846 * tau);
  }
  if (auto n = r.optional_map("noise")) {
    c.noise.bias = n->number_or("bias", 0.0);
    c.noise.gain = n->number_or("gain", 1.0, config::positive());
    c.noise.dropout_fraction = n->number_or("dropout_fraction", 0.0, config::Range{0.0, 1.0, false, true});
    c.noise.spike_fraction = n->number_or("spike_fraction", 0.0, config::Range{0.0, 1.0, false, true});
    c.noise.spike_sigma = n->number_or("spike_sigma", 10.0, config::positive());
    c.noise.correlation_time_s = n->number_or("correlation_time_s", 0.0, config::between(0.0, 1e4));
    c.noise.vibration_hz = n->number_or("vibration_hz", 0.0, config::between(0.0, 1e5));
    c.noise.vibration_amplitude = n->number_or("vibration_amplitude", 0.0, config::between(0.0, 1e9));
    if (c.noise.vibration_amplitude > 0.0 && !(c.noise.vibration_hz > 0.0))
      n->error("vibration_hz", "a vibration_amplitude needs its vibration_hz (> 0)");
    c.noise.drift_per_s = n->number_or("drift_per_s", 0.0, config::between(-1e9, 1e9));
    c.noise.quantisation = n->number_or("quantisation", 0.0, config::between(0.0, 1e9));
    n->finish();
  }
  if (auto s = r.optional_map("sampling")) {
    c.sampling.rate_hz = s->number("rate_hz", config::Range{0.0, 1e5, true, false});
    c.sampling.t_start_s = s->number("t_start_s", config::between(-3600.0, 86400.0));
    c.sampling.t_end_s = s->number("t_end_s", config::between(-3600.0, 86400.0));
    if (c.sampling.t_end_s <= c.sampling.t_start_s) s->error("t_end_s", "must be after t_start_s");
    else if ((c.sampling.t_end_s - c.sampling.t_start_s) * c.sampling.rate_hz > static_cast<double>(max_telemetry_rows))
      s->error("rate_hz", fmt::format("{:g} Hz over {:g} s is {:.3g} samples; a record holds at most {}", c.sampling.rate_hz,
                                      c.sampling.t_end_s - c.sampling.t_start_s,
                                      (c.sampling.t_end_s - c.sampling.t_start_s) * c.sampling.rate_hz, max_telemetry_rows));
    s->finish();
  }
  r.finish();
  return c;
}

// Splits a csv line at commas; each field with its 1-based character column.
struct Field {
  std::string_view text;
  int column;
};
std::vector<Field> split(const char* line) {
  std::vector<Field> out;
  const std::string_view s(line);
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    std::string_view f = s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    int col = static_cast<int>(start) + 1;
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) { f.remove_prefix(1); ++col; }
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    out.push_back({f, col});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// A whole field as a number; "nan" and "inf" parse (and are rejected by the caller).
bool parse_double(std::string_view f, double& v) {
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
  return res.ec == std::errc() && res.ptr == f.data() + f.size();
}

// "name[unit]" -> name, unit; false when the brackets are missing.
bool split_header(std::string_view h, std::string& name, std::string& unit) {
  const auto open = h.find('[');
  if (open == std::string_view::npos || h.empty() || h.back() != ']' || open == 0) return false;
  name = std::string(h.substr(0, open));
  unit = std::string(h.substr(open + 1, h.size() - open - 2));
  return true;
}

}  // namespace

ChannelSpec read_channel_spec(const std::string& name, MapReader r, const ModelNames& names) {
  return read_channel(name, std::move(r), names);
}

Observation read_observation_spec(const std::string& name, MapReader orr, const ModelNames& names) {
  Observation o;
  o.name = name;
  const std::string kind = orr.string("kind");
  if (kind == "peak") o.kind = ObservationKind::peak;
  else if (kind == "min") o.kind = ObservationKind::min;
  else if (kind == "at_event") o.kind = ObservationKind::at_event;
  else if (kind == "mean") o.kind = ObservationKind::mean;
  else if (!kind.empty()) orr.error("kind", fmt::format("unknown kind '{}' (one of: peak, min, at_event, mean)", kind));
  // a channel spec for `icarus synth` may leave the value out; load_record requires it
  o.value = orr.has("value") ? orr.number("value") : std::numeric_limits<double>::quiet_NaN();
  if (orr.has("window_s")) {
    const std::vector<double> w = orr.numbers("window_s", 2);
    if (w.size() != 2 || !(w[1] > w[0])) orr.error("window_s", "expected [start, end] in record time, end after start");
    else o.window_s = std::make_pair(w[0], w[1]);
  }
  o.rate_hz = orr.number_or("rate_hz", 0.0, config::between(0.0, 1e5));
  if (o.kind == ObservationKind::at_event) {
    o.event = orr.string("event");
    if (!o.event.empty() && !names.has_event(o.event)) {
      std::string list;
      for (const auto& n : names.events) list += (list.empty() ? "" : ", ") + n;
      orr.error("event", fmt::format("the model has no event '{}' (its events: {})", o.event, list));
    }
    if (o.window_s) orr.error("window_s", "an at_event observation takes its time from its event, not a window");
  } else {
    if (orr.has("event")) orr.error("event", "only an at_event observation names an event");
    if (!o.window_s && !orr.has("window_s"))
      orr.error("window_s", fmt::format("a {} observation needs its window_s: [start, end] in record time, s",
                                        to_string(o.kind)));
  }
  // the remaining keys describe the sensor, as a channel's do (read_channel finishes)
  o.sensor = read_channel(o.name, orr, names);
  if (o.sensor.sampling.rate_hz > 0.0)
    orr.errors().add(orr.file(), orr.mark(), orr.key_path("sampling"),
               "an observation has no sampling block: rate_hz and window_s say where it is sampled");
  return o;
}

std::vector<Observation> read_observations(MapReader& r, const ModelNames& names, bool require_value) {
  std::vector<Observation> out;
  const auto ob = r.optional_node("observations");
  if (!ob) return out;
  if (!ob->IsMap()) {
    r.error_at(*ob, "observations", "expected a mapping of observation name to its description");
    return out;
  }
  for (const auto& kv : *ob) {
    const std::string name = kv.first.as<std::string>();
    MapReader orr(kv.second, r.key_path("observations." + name), r.file(), r.errors());
    if (!orr.valid()) continue;
    out.push_back(read_observation_spec(name, orr, names));
    if (require_value && std::isnan(out.back().value)) orr.error("value", "missing required key 'value'");
  }
  return out;
}

static TestRecord load_record_spec_unguarded(const std::string& yaml_path) {
  ErrorList errors;
  TestRecord rec;
  rec.yaml_path = yaml_path;
  rec.dir = fs::path(yaml_path).parent_path().string();
  const auto root = config::load_yaml_file(yaml_path, errors);
  if (!root) throw config::ConfigException(errors);
  MapReader r(*root, "", yaml_path, errors);
  config::expect_schema(r, "icarus-record/1");
  rec.id = r.string("id");
  if (r.has("id")) {
    // the id names this test's folder in a fit's outputs: a plain name, never a path
    std::string why;
    if (!is_plain_name(rec.id, &why)) r.error("id", fmt::format("'{}' {}", rec.id, why));
  }
  const std::string kind = r.string("kind");
  if (kind == "sled") rec.kind = RecordKind::sled;
  else if (kind == "flight") rec.kind = RecordKind::flight;
  else if (kind == "drop") rec.kind = RecordKind::drop;
  else if (kind == "stand") rec.kind = RecordKind::stand;
  else if (!kind.empty()) r.error("kind", fmt::format("unknown kind '{}' (one of: sled, flight, drop, stand)", kind));
  ModelNames names = seat_system_names();  // until the case is read
  bool case_loaded = false;
  const std::string case_rel = r.string("case");
  if (!case_rel.empty()) {
    const fs::path p = fs::path(case_rel).is_absolute() ? fs::path(case_rel) : fs::path(rec.dir) / case_rel;
    rec.case_path = p.lexically_normal().string();
    rec.case_found_by = "the record folder";
    std::error_code ec;
    // issue 34: a record folder moved away from its case (to an archive, another machine)
    // finds it through ICARUS_CASE_PATH: each folder of it, with the path as written and
    // then the file's name alone; the first that exists, and the record says which
    std::vector<std::string> tried = {rec.case_path};
    if (!fs::is_regular_file(rec.case_path, ec) && !fs::path(case_rel).is_absolute())
      if (const char* env = std::getenv("ICARUS_CASE_PATH"); env && *env) {
        std::string_view rest(env);
        bool found = false;
        while (!found) {
          const auto colon = rest.find(':');
          const std::string dir(rest.substr(0, colon));
          if (!dir.empty())
            for (const fs::path& cand : {fs::path(dir) / case_rel, fs::path(dir) / fs::path(case_rel).filename()}) {
              const std::string c = cand.lexically_normal().string();
              if (std::find(tried.begin(), tried.end(), c) != tried.end()) continue;
              tried.push_back(c);
              if (fs::is_regular_file(c, ec)) {
                rec.case_path = c;
                rec.case_found_by = "ICARUS_CASE_PATH (" + dir + ")";
                found = true;
                break;
              }
            }
          if (colon == std::string_view::npos) break;
          rest.remove_prefix(colon + 1);
        }
      }
    if (!fs::is_regular_file(rec.case_path, ec)) {
      std::string list;
      for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
      r.error("case", fmt::format("no case file '{}' (resolved against the record folder{}; tried {})", case_rel,
                                  std::getenv("ICARUS_CASE_PATH") ? " and ICARUS_CASE_PATH" : ", and no ICARUS_CASE_PATH is set",
                                  list));
    } else {
      // the file named must be a case (a system file or a fit spec is a common slip)
      ErrorList case_errors;
      const auto c = config::load_yaml_file(rec.case_path, case_errors);
      const std::string schema = c ? config::scalar_at(*c, "schema") : "";
      if (!c) r.error("case", fmt::format("the case file '{}' does not load: {}", rec.case_path, case_errors.errors().front().message));
      else if (schema != "icarus-case/1")
        r.error("case", fmt::format("'{}' is not a case file (schema '{}', expected 'icarus-case/1')", rec.case_path, schema));
      else {
        // the bodies, lines and events the record may name are its model's
        try {
          names = model_names(config::load_case(rec.case_path));
          case_loaded = true;
        } catch (const config::ConfigException& e) {
          r.error("case", fmt::format("the case file '{}' does not load: {}", rec.case_path,
                                      e.errors().errors().empty() ? e.what() : e.errors().errors().front().format()));
        } catch (const std::exception& e) {
          r.error("case", fmt::format("the case file '{}' does not load: {}", rec.case_path, e.what()));
        }
      }
    }
  }
  // without its model, a record's body, line and event names cannot be checked: the
  // case's error is the one to report, not one per channel
  if (!case_loaded) names.any = true;
  rec.description = r.string_or("description", "");
  rec.time_zero_s = r.number_or("time_zero_s", 0.0, config::between(-3600.0, 86400.0));
  if (auto k = r.optional_map("known")) read_known(*k, rec.known);
  if (const auto ch = r.optional_node("channels")) {
    if (!ch->IsMap() || ch->size() == 0) {
      r.error_at(*ch, "channels", "expected a mapping of channel name to its description");
    } else {
      for (const auto& kv : *ch) {
        const std::string name = kv.first.as<std::string>();
        if (name.empty() || name.find_first_of(",[]\" ") != std::string::npos)
          errors.add(yaml_path, kv.first.Mark(), "channels." + name,
                     "a channel name may not be empty or hold commas, brackets, quotes or spaces");
        rec.channels.push_back(read_channel(name, MapReader(kv.second, "channels." + name, yaml_path, errors), names));
      }
    }
  } else {
    r.error("channels", "missing required key 'channels'");
  }
  if (const auto ev = r.optional_node("events")) {
    if (!ev->IsMap()) {
      r.error_at(*ev, "events", "expected a mapping of event name to {t_s, sigma_s}");
    } else {
      for (const auto& kv : *ev) {
        EventMarker e;
        e.name = kv.first.as<std::string>();
        MapReader er(kv.second, "events." + e.name, yaml_path, errors);
        if (!names.has_event(e.name)) {
          std::string list;
          for (const auto& n : names.events) list += (list.empty() ? "" : ", ") + n;
          errors.add(yaml_path, kv.first.Mark(), "events." + e.name,
                     fmt::format("the model has no event '{}' (its events: {})", e.name, list));
        }
        // a channel spec for `icarus synth` may leave t_s out; load_record requires it
        e.t_s = er.has("t_s") ? er.number("t_s") : std::numeric_limits<double>::quiet_NaN();
        e.sigma_s = er.number("sigma_s", config::positive());
        er.finish();
        rec.events.push_back(e);
      }
    }
  }
  rec.observations = read_observations(r, names, false);
  r.optional_node("synth");  // provenance written by `icarus synth`; free form
  r.finish();
  if (!errors.empty()) throw config::ConfigException(errors);
  return rec;
}

TestRecord load_record_spec(const std::string& yaml_path) {
  return config::with_yaml_errors(yaml_path, [&] { return load_record_spec_unguarded(yaml_path); });
}

void read_telemetry(const std::string& csv_path, TestRecord& rec, ErrorList& errors) {
  rec.csv_path = csv_path;
  constexpr std::size_t max_errors = 25;
  const std::size_t errors_before = errors.size();
  bool capped = false;
  auto err = [&](int line, int col, const std::string& key, const std::string& msg) {
    if (capped) return;
    if (errors.size() - errors_before >= max_errors) {
      capped = true;
      config::ConfigError e;
      e.file = csv_path;
      e.line = line;
      e.column = 1;
      e.key_path = "(file)";
      e.message = fmt::format("more than {} errors; reading stopped here", max_errors);
      errors.add(e);
      return;
    }
    config::ConfigError e;
    e.file = csv_path;
    e.line = line;
    e.column = col;
    e.key_path = key;
    e.message = msg;
    errors.add(e);
  };
  std::error_code ec;
  if (fs::is_directory(csv_path, ec)) {
    err(0, 0, "(file)", "is a folder; expected the telemetry CSV file");
    return;
  }
  // a FIFO or a device would block the read for ever (or read without end): only a
  // regular file is a record's telemetry
  if (const fs::file_status st = fs::status(csv_path, ec); !ec && st.type() != fs::file_type::regular &&
                                                            st.type() != fs::file_type::not_found) {
    err(0, 0, "(file)", "is not a regular file (a FIFO, a device); expected the telemetry CSV file");
    return;
  }
  const std::uintmax_t bytes = fs::file_size(csv_path, ec);
  if (!ec && bytes > max_telemetry_bytes) {
    err(0, 0, "(file)", fmt::format("is {:.0f} MB; a telemetry file is at most {:.0f} MB (about {} million rows of ten "
                                    "channels): cut the record to the test's span, or split it",
                                    static_cast<double>(bytes) / 1e6, static_cast<double>(max_telemetry_bytes) / 1e6,
                                    max_telemetry_rows / 1000000));
    return;
  }
  std::unique_ptr<io::LineReader> in;
  try {
    in = std::make_unique<io::LineReader>(csv_path);
  } catch (const std::exception&) {
    config::ConfigError e;
    e.file = csv_path;
    e.key_path = "(file)";
    e.message = "cannot open file";
    errors.add(e);
    return;
  }
  char* line = nullptr;
  try {
    line = in->next_line();
  } catch (const std::exception& ex) {
    err(1, 1, "(file)", ex.what());
    return;
  }
  if (!line) {
    err(1, 1, "(header)", "the file is empty: expected a header t[s],channel[unit],...");
    return;
  }
  if (const char* cr = std::strchr(line, '\r'); cr && cr[1] != '\0') {
    err(1, static_cast<int>(cr - line) + 1, "(file)",
        "lines end in a bare carriage return (CR, old Mac style); convert the file to LF or CRLF line endings");
    return;
  }
  // header: t[s] then channel[unit]; each against record.yaml
  const auto head = split(line);
  std::vector<ChannelSpec> ordered;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < head.size(); ++i) {
    std::string name, unit;
    if (!split_header(head[i].text, name, unit)) {
      err(1, head[i].column, "(header)", fmt::format("'{}' is not of the form name[unit]", head[i].text));
      continue;
    }
    if (i == 0) {
      if (name != "t" || unit != "s") err(1, head[i].column, "(header)", "the first column must be t[s]");
      continue;
    }
    if (!seen.insert(name).second) {
      err(1, head[i].column, name, "this channel appears twice in the header");
      continue;
    }
    const int c = rec.channel_index(name);
    if (c < 0) {
      err(1, head[i].column, name, "channel is in telemetry.csv but not in record.yaml");
      ordered.push_back(ChannelSpec{});
      continue;
    }
    ChannelSpec spec = rec.channels[static_cast<std::size_t>(c)];
    if (!find_unit(spec.sensor.quantity, unit))
      err(1, head[i].column, name,
          fmt::format("unknown unit '{}' for {} (one of: {})", unit, to_string(spec.sensor.quantity),
                      unit_names(spec.sensor.quantity)));
    else if (unit != spec.unit)
      err(1, head[i].column, name, fmt::format("unit '{}' differs from record.yaml's '{}'", unit, spec.unit));
    ordered.push_back(spec);
  }
  for (const auto& c : rec.channels)
    if (!seen.count(c.name))
      err(1, 1, c.name, fmt::format("channel is in record.yaml ({}) but not in telemetry.csv", rec.yaml_path));
  if (!errors.empty()) return;
  rec.channels = ordered;
  const std::size_t ncols = head.size();
  rec.values.assign(rec.channels.size(), {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    while ((line = in->next_line()) != nullptr) {
      const int ln = static_cast<int>(in->get_file_line());
      if (capped) return;
      if (rec.t_s.size() >= max_telemetry_rows) {
        err(ln, 1, "(file)", fmt::format("more than {} data rows; cut the record to the test's span, or split it",
                                         max_telemetry_rows));
        return;
      }
      if (line[0] == '\0') continue;  // a blank line (e.g. at the end)
      const auto f = split(line);
      if (f.size() != ncols) {
        err(ln, f.back().column, "(row)",
            fmt::format("{} fields, the header has {} ({} row)", f.size(), ncols, f.size() < ncols ? "short" : "long"));
        continue;
      }
      double t = 0.0;
      if (f[0].text.empty() || !parse_double(f[0].text, t) || !std::isfinite(t)) {
        err(ln, f[0].column, "t", fmt::format("'{}' is not a finite time", f[0].text));
        continue;
      }
      if (!rec.t_s.empty() && t <= rec.t_s.back()) {
        err(ln, f[0].column, "t",
            t == rec.t_s.back() ? fmt::format("duplicate time {} s", t)
                                : fmt::format("time {} s is before the previous row's {} s", t, rec.t_s.back()));
        continue;
      }
      rec.t_s.push_back(t);
      for (std::size_t c = 1; c < ncols; ++c) {
        double v = nan;
        if (!f[c].text.empty()) {
          if (!parse_double(f[c].text, v) || !std::isfinite(v)) {
            err(ln, f[c].column, rec.channels[c - 1].name,
                fmt::format("'{}' is not a finite number (leave the cell empty for a missing sample)", f[c].text));
            v = nan;
          }
        }
        rec.values[c - 1].push_back(v);
      }
    }
  } catch (const std::exception& ex) {
    err(static_cast<int>(in->get_file_line()), 1, "(file)", ex.what());
  }
  if (errors.empty() && rec.t_s.empty()) err(2, 1, "(file)", "no data rows after the header");
}

TestRecord load_record(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (!fs::is_directory(d, ec)) {
    ErrorList errors;
    config::ConfigError e;
    e.file = dir;
    e.key_path = "(record)";
    e.message = "not a folder (a record is a folder with record.yaml and telemetry.csv)";
    errors.add(e);
    throw config::ConfigException(errors);
  }
  TestRecord rec = load_record_spec((d / "record.yaml").string());
  rec.dir = dir;
  ErrorList errors;
  for (const auto& e : rec.events)
    if (std::isnan(e.t_s)) {
      config::ConfigError ce;
      ce.file = rec.yaml_path;
      ce.key_path = "events." + e.name + ".t_s";
      ce.message = "missing required key 't_s' (only a channel spec for synth may leave it out)";
      errors.add(ce);
    }
  for (const auto& o : rec.observations)
    if (std::isnan(o.value)) {
      config::ConfigError ce;
      ce.file = rec.yaml_path;
      ce.key_path = "observations." + o.name + ".value";
      ce.message = "missing required key 'value' (only a channel spec for synth may leave it out)";
      errors.add(ce);
    }
  read_telemetry((d / "telemetry.csv").string(), rec, errors);
  if (!errors.empty()) throw config::ConfigException(errors);
  return rec;
}

}  // namespace icarus::fit

namespace icarus::fit {

void read_known(config::MapReader& k, TestRecord::Known& known) {
  // values measured for this test (docs/fitting.md, "Per-test known values")
  if (auto kp = k.optional_map("parameters")) {
    for (const std::string& id : kp->keys()) {
      const auto q = find_param(id);
      if (!q) {
        kp->error(id, fmt::format("'{}' is not a parameter", id));
        kp->number_or(id, 0.0);
        continue;
      }
      const ParamInfo& info = param_info(q->role);
      known.parameters.push_back(
          {*q, kp->number(id, config::Range{info.lo, info.hi, info.lo_open, false})});
    }
    kp->finish();
  }
  if (auto ks = k.optional_map("start")) {
    if (ks->has("speed_ktas"))
      known.true_airspeed_ft_s = units::kt_to_ft_s(ks->number("speed_ktas", config::Range{0.0, 2000.0, true, false}));
    if (ks->has("true_airspeed_ft_s"))
      known.true_airspeed_ft_s = ks->number("true_airspeed_ft_s", config::Range{0.0, 3500.0, true, false});
    if (ks->has("speed_ktas") && ks->has("true_airspeed_ft_s"))
      ks->error("true_airspeed_ft_s", "give speed_ktas or true_airspeed_ft_s, not both");
    if (ks->has("altitude_ft")) known.altitude_ft = ks->number("altitude_ft", config::between(-1000, 100000));
    if (ks->has("flight_path_deg")) known.flight_path_deg = ks->number("flight_path_deg", config::between(-90, 90));
    if (ks->has("heading_deg")) known.heading_deg = ks->number("heading_deg", config::between(-360, 360));
    ks->finish();
  }
  k.finish();
}

void apply_known(const TestRecord& rec, Model& model) {
  if (rec.known.empty()) return;
  const std::string where = rec.yaml_path.empty() ? rec.id : rec.yaml_path;
  if (!rec.known.parameters.empty()) {
    const std::vector<ParamId> bound = bound_parameters(model);
    ParameterSet p = model.nominal();
    for (const auto& [q, v] : rec.known.parameters) {
      if (std::find(bound.begin(), bound.end(), q) == bound.end())
        throw std::invalid_argument(fmt::format("{}: known.parameters.{}: the system of its case ({}) has no such parameter",
                                                where, param_name(q), model.system_file));
      p[q] = v;
    }
    model.set_nominal(p);
  }
  const auto& k = rec.known;
  if (k.true_airspeed_ft_s || k.altitude_ft || k.flight_path_deg || k.heading_deg) {
    if (model.settings.start == StartStage::handle_pull)
      throw std::invalid_argument(fmt::format("{}: known.start: its case ({}) starts at handle pull, from its carrier's "
                                              "state; a known start is for a drop or a release",
                                              where, model.case_file));
    DropStart& d = model.settings.drop;
    if (k.true_airspeed_ft_s) d.true_airspeed_ft_s = *k.true_airspeed_ft_s;
    if (k.altitude_ft) d.altitude_ft = *k.altitude_ft;
    if (k.flight_path_deg) d.flight_path_rad = *k.flight_path_deg * units::deg;  // as the case's start reads them
    if (k.heading_deg) d.heading_rad = *k.heading_deg * units::deg;
  }
}

}  // namespace icarus::fit
