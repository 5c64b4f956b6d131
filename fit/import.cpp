#include "fit/import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <map>

#include "fit/csv_parser.hpp"

#include "fit/files.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/atmosphere.hpp"

namespace fs = std::filesystem;

namespace icarus::fit {

using config::ErrorList;
using config::MapReader;

namespace {

constexpr std::size_t max_rows = 2'000'000;  // as a record's telemetry
constexpr std::size_t max_errors = 25;

enum class TimeFormat { seconds, clock, epoch_counter };

// One log file: its layout, its clock and the channels it holds (the map's top level for
// the main file; an entry of `join:` for another logged beside it, on the same clock).
struct Column {
  std::string name, raw_unit;
  // the header names it reads: one (`column`), the axes of a `magnitude_of`, the terms of a `sum_of`
  std::vector<std::string> columns;
  enum class Combine { single, magnitude, sum } combine = Combine::single;
  double scale = 1.0, offset = 0.0;
  // from_pressure: the source is a static pressure in this unit (its factor to psf),
  // converted to the standard atmosphere's pressure altitude in the channel's unit
  double pressure_to_psf = 0.0;  // 0: no conversion
  std::string pressure_unit;
  double altitude_from_ft = 1.0;  // ft -> the channel's unit
  std::size_t channel = 0;        // its channel in the record
};
struct Source {
  std::string log_path;  // the file
  std::string prefix;    // the map's keys of its blocks: "" (the main file) or "join[k]."
  char separator = ',', decimal = '.';
  int header_lines = 1, names_line = 1, units_line = 0;
  bool latin1 = false;
  std::string time_column, counter_column;
  TimeFormat time_format = TimeFormat::seconds;
  double time_scale = 1.0, counter_rate_hz = 0.0;
  double offset_s = 0.0;  // join: its clock minus the main file's
  std::vector<Column> columns;  // its channels, in map order
};

struct MapFile {
  std::vector<Source> sources;  // the main file first, then the joined ones
  // window_s: each end a record time, or an instant found in the data plus an offset
  // (`release - 1.5`, `peak(box_a) + 3.5`)
  struct WindowEnd {
    enum class Anchor { time, release, peak } anchor = Anchor::time;
    std::string channel;  // of peak(...)
    double offset_s = 0.0;
    std::string text;     // as the map gives it (messages)
  };
  std::optional<std::pair<WindowEnd, WindowEnd>> window;
  std::string release_channel;
  // the free fall after release: |f| under threshold_g for hold_s, a spike above it of
  // at most spike_s tolerated; the release itself where |f| last fell through onset_g
  double release_threshold_g = 0.5, release_hold_s = 0.2, release_spike_s = 0.1, release_onset_g = 0.6;
};

char separator_of(const std::string& s, bool& ok) {
  ok = true;
  if (s == "," || s == "comma") return ',';
  if (s == ";" || s == "semicolon") return ';';
  if (s == "tab" || s == "\t") return '\t';
  if (s == "space" || s == " ") return ' ';
  ok = false;
  return ',';
}

// Latin-1 bytes to UTF-8 (a legacy units line: "\xb0/s" is "deg/s" written with a degree sign).
std::string latin1_to_utf8(std::string_view s) {
  std::string o;
  for (unsigned char c : s) {
    if (c < 0x80) {
      o += static_cast<char>(c);
    } else {
      o += static_cast<char>(0xC0 | (c >> 6));
      o += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return o;
}

struct Field {
  std::string text;
  int column;  // 1-based character column
};

// A line split at the separator; each field trimmed (and unquoted) with its column.
std::vector<Field> split(std::string_view line, char sep) {
  std::vector<Field> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = line.find(sep, start);
    std::string_view f = line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start);
    int col = static_cast<int>(start) + 1;
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t') && sep != f.front()) { f.remove_prefix(1); ++col; }
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') { f = f.substr(1, f.size() - 2); ++col; }
    out.push_back({std::string(f), col});
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return out;
}

bool parse_number(std::string s, char decimal, double& v) {
  // with a decimal comma, a point is another file's number, not this one's (issue 33:
  // "3.04" among "3,04" was read silently)
  if (decimal == ',' && s.find('.') != std::string::npos) return false;
  if (decimal == ',') std::replace(s.begin(), s.end(), ',', '.');
  std::string_view f(s);
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size() && std::isfinite(v);
}

// `release - 1.5`, `peak(box_a) + 3.5`, `release`, or a number: one end of window_s.
bool parse_window_end(const std::string& text, MapFile::WindowEnd& e, std::string& why) {
  e = MapFile::WindowEnd{};
  e.text = text;
  std::string_view v(text);
  auto trim = [](std::string_view x) {
    while (!x.empty() && x.front() == ' ') x.remove_prefix(1);
    while (!x.empty() && x.back() == ' ') x.remove_suffix(1);
    return x;
  };
  v = trim(v);
  auto number = [](std::string_view x, double& out) { return parse_number(std::string(x), '.', out); };
  if (number(v, e.offset_s)) return true;
  if (v.substr(0, 7) == "release") {
    e.anchor = MapFile::WindowEnd::Anchor::release;
    v.remove_prefix(7);
  } else if (v.substr(0, 5) == "peak(") {
    const std::size_t close = v.find(')');
    if (close == std::string_view::npos) {
      why = "peak( without its )";
      return false;
    }
    e.anchor = MapFile::WindowEnd::Anchor::peak;
    e.channel = std::string(trim(v.substr(5, close - 5)));
    if (e.channel.empty()) {
      why = "peak() names no channel";
      return false;
    }
    v.remove_prefix(close + 1);
  } else {
    why = "expected a time (s), or release or peak(CHANNEL) with an optional + or - offset in s";
    return false;
  }
  v = trim(v);
  if (v.empty()) return true;
  const char sign = v.front();
  if (sign != '+' && sign != '-') {
    why = fmt::format("'{}' after the anchor: expected + or - and an offset in s", std::string(v));
    return false;
  }
  v = trim(v.substr(1));
  if (!number(v, e.offset_s) || e.offset_s < 0.0) {
    why = fmt::format("'{}' is not an offset in s", std::string(v));
    return false;
  }
  if (sign == '-') e.offset_s = -e.offset_s;
  return true;
}

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

// "[YYYY-MM-DD[ |T]]HH:MM:SS[.|,fff]" -> days from 1970 (0 without a date) and seconds
// from midnight; has_date says which. False when it is not such a time.
bool parse_clock(const std::string& s, long& day, double& t, bool& has_date) {
  std::string_view v(s);
  long days = 0;
  has_date = false;
  if (v.size() >= 10 && v[4] == '-' && v[7] == '-') {
    int y = 0, mo = 0, d = 0;
    if (std::from_chars(v.data(), v.data() + 4, y).ec != std::errc() ||
        std::from_chars(v.data() + 5, v.data() + 7, mo).ec != std::errc() ||
        std::from_chars(v.data() + 8, v.data() + 10, d).ec != std::errc() || mo < 1 || mo > 12 || d < 1)
      return false;
    // no 30 February (issue 33: days_from_civil would have run it into March)
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    static constexpr int month_days[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (d > month_days[mo - 1] + (mo == 2 && leap ? 1 : 0)) return false;
    days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
    has_date = true;
    v.remove_prefix(10);
    if (v.empty() || (v.front() != ' ' && v.front() != 'T')) return false;
    v.remove_prefix(1);
  }
  if (v.size() < 8 || v[2] != ':' || v[5] != ':') return false;
  int h = 0, mi = 0;
  if (std::from_chars(v.data(), v.data() + 2, h).ec != std::errc() ||
      std::from_chars(v.data() + 3, v.data() + 5, mi).ec != std::errc() || h > 23 || mi > 59)
    return false;
  std::string sec(v.substr(6));
  std::replace(sec.begin(), sec.end(), ',', '.');
  double sc = 0.0;
  const auto r = std::from_chars(sec.data(), sec.data() + sec.size(), sc);
  if (r.ec != std::errc() || r.ptr != sec.data() + sec.size() || sc < 0.0 || sc >= 61.0) return false;
  day = days;
  t = h * 3600.0 + mi * 60.0 + sc;
  return true;
}

// The release in a log of |f| (g; NaN: not looked at): the first sample from which |f|
// stays under threshold for hold_s, a run above it of at most spike_s tolerated (a knock
// just after release); then back, within hold_s, to where |f| last fell through onset_g
// (the box hanging reads 1 g), interpolated between the two samples around it.
std::optional<double> detect_release(const std::vector<double>& t, const std::vector<double>& g, double threshold,
                                     double hold_s, double spike_s, double onset_g) {
  const std::size_t n = t.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(g[i]) || g[i] >= threshold) continue;
    bool holds = true;
    double above_since = std::numeric_limits<double>::quiet_NaN();
    std::size_t j = i;
    for (; j < n && t[j] <= t[i] + hold_s; ++j) {
      if (std::isnan(g[j])) continue;
      if (g[j] < threshold) {
        above_since = std::numeric_limits<double>::quiet_NaN();
      } else {
        if (std::isnan(above_since)) above_since = t[j];
        if (t[j] - above_since > spike_s) {
          holds = false;
          break;
        }
      }
    }
    if (!holds || j >= n) continue;
    // the onset: the last sample at or above onset_g before i (within hold_s), and the
    // first one after it, below
    for (std::size_t k = i; k-- > 0 && t[k] >= t[i] - hold_s;) {
      if (std::isnan(g[k])) continue;
      if (g[k] >= onset_g) {
        std::size_t k1 = k + 1;
        while (k1 < i && std::isnan(g[k1])) ++k1;
        const double w = (g[k] - onset_g) / std::max(g[k] - g[k1], 1e-12);
        return t[k] + std::clamp(w, 0.0, 1.0) * (t[k1] - t[k]);
      }
    }
    return t[i];
  }
  return std::nullopt;
}

// A file's `format` (optional) and `time` blocks.
void read_layout(MapReader& r, Source& src) {
  if (auto f = r.optional_map("format")) {
    bool ok = true;
    const std::string sep = f->string_or("separator", ",");
    src.separator = separator_of(sep, ok);
    if (!ok) f->error("separator", fmt::format("'{}' is not a separator (one of: ',', ';', tab, space)", sep));
    const std::string dec = f->string_or("decimal", ".");
    if (dec == "." || dec == ",") src.decimal = dec[0];
    else f->error("decimal", fmt::format("'{}' is not a decimal mark (one of: '.', ',')", dec));
    if (src.decimal == ',' && src.separator == ',') f->error("decimal", "a decimal comma needs another separator (';' or tab)");
    src.header_lines = static_cast<int>(f->whole_number_or("header_lines", 1, config::between(0, 100)));
    src.names_line = static_cast<int>(f->whole_number_or("names_line", 1, config::between(1, 100)));
    src.units_line = static_cast<int>(f->whole_number_or("units_line", 0, config::between(0, 100)));
    if (src.names_line > src.header_lines) f->error("names_line", "must be one of the header lines (1 to header_lines)");
    if (src.units_line > src.header_lines) f->error("units_line", "must be one of the header lines (1 to header_lines)");
    const std::string enc = f->string_or("encoding", "utf-8");
    if (enc == "latin1" || enc == "iso-8859-1") src.latin1 = true;
    else if (enc != "utf-8") f->error("encoding", fmt::format("'{}' is not an encoding this reads (utf-8, latin1)", enc));
    f->finish();
  }
  {
    MapReader t = r.map("time");
    src.time_column = t.string("column");
    const std::string fm = t.string_or("format", "seconds");
    if (fm == "seconds") src.time_format = TimeFormat::seconds;
    else if (fm == "clock") src.time_format = TimeFormat::clock;
    else if (fm == "epoch_counter") src.time_format = TimeFormat::epoch_counter;
    else t.error("format", fmt::format("unknown time format '{}' (one of: seconds, clock, epoch_counter)", fm));
    if (src.time_format == TimeFormat::seconds) {
      const std::string u = t.string_or("unit", "s");
      if (u == "s") src.time_scale = 1.0;
      else if (u == "ms") src.time_scale = 1e-3;
      else if (u == "us") src.time_scale = 1e-6;
      else t.error("unit", fmt::format("'{}' is not a time unit (one of: s, ms, us)", u));
    }
    if (src.time_format == TimeFormat::epoch_counter) {
      src.counter_column = t.string("counter_column");
      src.counter_rate_hz = t.number("counter_rate_hz", config::Range{0.0, 1e6, true, false});
    }
    t.finish();
  }
}

MapFile read_map(MapReader& r, const std::string& map_path, TestRecord& rec, ModelNames& names,
                 std::vector<std::pair<std::string, YAML::Node>>& channel_nodes) {
  MapFile m;
  config::expect_schema(r, "icarus-import/1");
  m.sources.emplace_back();
  read_layout(r, m.sources.front());
  if (const auto w = r.optional_node("window_s")) {
    // [start, end] or {from: start, to: end}; each a record time or an instant of the data
    std::vector<std::pair<YAML::Node, std::string>> ends;
    if (w->IsSequence() && w->size() == 2) ends = {{(*w)[0], "window_s[0]"}, {(*w)[1], "window_s[1]"}};
    else if (w->IsMap() && w->size() == 2 && (*w)["from"] && (*w)["to"]) ends = {{(*w)["from"], "window_s.from"}, {(*w)["to"], "window_s.to"}};
    if (ends.empty()) {
      r.error_at(*w, "window_s", "expected [start, end] or {from: start, to: end}: record times (s), or release or "
                                 "peak(CHANNEL) with an offset ('release - 1.5', 'peak(box_a) + 3.5')");
    } else {
      MapFile::WindowEnd e[2];
      bool ok = true;
      for (int i = 0; i < 2; ++i) {
        std::string why;
        if (!ends[static_cast<std::size_t>(i)].first.IsScalar() ||
            !parse_window_end(ends[static_cast<std::size_t>(i)].first.Scalar(), e[i], why)) {
          r.error_at(ends[static_cast<std::size_t>(i)].first, ends[static_cast<std::size_t>(i)].second,
                     why.empty() ? "expected a scalar" : why);
          ok = false;
        }
      }
      using A = MapFile::WindowEnd::Anchor;
      if (ok && e[0].anchor == A::time && e[1].anchor == A::time && !(e[1].offset_s > e[0].offset_s))
        r.error_at(*w, "window_s", "the end must come after the start");
      else if (ok && e[0].anchor == e[1].anchor && e[0].channel == e[1].channel && !(e[1].offset_s > e[0].offset_s))
        r.error_at(*w, "window_s", "the end must come after the start");
      else if (ok) m.window = std::make_pair(e[0], e[1]);
    }
  }
  {
    MapReader rr = r.map("record");
    rec.id = rr.string("id");
    std::string why;
    if (!rec.id.empty() && !is_plain_name(rec.id, &why)) rr.error("id", fmt::format("'{}' {}", rec.id, why));
    const std::string kind = rr.string("kind");
    if (kind == "sled") rec.kind = RecordKind::sled;
    else if (kind == "flight") rec.kind = RecordKind::flight;
    else if (kind == "drop") rec.kind = RecordKind::drop;
    else if (kind == "stand") rec.kind = RecordKind::stand;
    else if (!kind.empty()) rr.error("kind", fmt::format("unknown kind '{}' (one of: sled, flight, drop, stand)", kind));
    const std::string case_rel = rr.string("case");
    rec.description = rr.string_or("description", "");
    // record time of handle pull or release, when known (film, a break wire); a detected
    // release (below) sets it instead
    rec.time_zero_s = rr.number_or("time_zero_s", 0.0, config::between(-86400.0, 86400.0));
    if (auto k = rr.optional_map("known")) read_known(*k, rec.known);  // this test's measured values
    if (rr.has("time_zero_s") && r.has("release"))
      rr.error("time_zero_s", "give time_zero_s or a release to detect, not both");
    if (!case_rel.empty()) {
      const fs::path p = fs::path(case_rel).is_absolute() ? fs::path(case_rel) : fs::path(map_path).parent_path() / case_rel;
      rec.case_path = fs::absolute(p).lexically_normal().string();
      try {
        names = model_names(config::load_case(rec.case_path));
      } catch (const config::ConfigException& e) {
        rr.error("case", fmt::format("the case file '{}' does not load: {}", rec.case_path,
                                     e.errors().errors().empty() ? e.what() : e.errors().errors().front().format()));
      } catch (const std::exception& e) {
        rr.error("case", fmt::format("the case file '{}' does not load: {}", rec.case_path, e.what()));
      }
    }
    rr.finish();
  }
  if (auto rel = r.optional_map("release")) {
    m.release_channel = rel->string("channel");
    m.release_threshold_g = rel->number_or("threshold_g", 0.5, config::Range{0.0, 5.0, true, true});
    m.release_hold_s = rel->number_or("hold_s", 0.2, config::Range{0.0, 60.0, true, true});
    m.release_spike_s = rel->number_or("spike_s", 0.1, config::Range{0.0, 60.0, false, false});
    m.release_onset_g = rel->number_or("onset_g", 0.6, config::Range{0.0, 5.0, true, true});
    if (m.release_onset_g < m.release_threshold_g)
      rel->error("onset_g", fmt::format("{:g} g is below threshold_g ({:g} g): the fall passes onset_g first",
                                        m.release_onset_g, m.release_threshold_g));
    rel->finish();
  }
  if (const auto ch = r.optional_node("channels"); ch && ch->IsMap() && ch->size() > 0) {
    for (const auto& kv : *ch) channel_nodes.push_back({kv.first.as<std::string>(), kv.second});
  } else {
    r.error("channels", "expected a mapping of channel name to {column, scale, offset, and the record's channel keys}");
  }
  return m;
}

}  // namespace

namespace {
// A source's channels (the map's `channels:` of its block): each column, or the
// magnitude or the sum of several, its scale, offset and pressure conversion, then the
// record's channel keys; appended to rec.channels.
void read_channels(const std::vector<std::pair<std::string, YAML::Node>>& nodes, Source& src, TestRecord& rec,
                   ModelNames& names, const std::string& map_path, ErrorList& errors) {
  for (const auto& [name, node] : nodes) {
    const std::string key = src.prefix + "channels." + name;
    MapReader cr(node, key, map_path, errors);
    if (!cr.valid()) continue;
    if (rec.channel_index(name) >= 0) {
      errors.add(map_path, node.Mark(), key, fmt::format("channel '{}' is named twice in the map", name));
      continue;
    }
    Column col;
    col.name = name;
    // its source: one column, or the magnitude or the sum of several
    const int given = int(cr.has("column")) + int(cr.has("magnitude_of")) + int(cr.has("sum_of"));
    if (given != 1) {
      cr.error("column", "give one of column, magnitude_of ([X, Y, Z]) or sum_of ([A, B, ...])");
    } else if (cr.has("column")) {
      col.columns = {cr.string("column")};
    } else {
      const std::string k = cr.has("magnitude_of") ? "magnitude_of" : "sum_of";
      col.combine = k == "magnitude_of" ? Column::Combine::magnitude : Column::Combine::sum;
      const YAML::Node list = cr.node(k);
      if (list.IsSequence() && list.size() >= 2 && list.size() <= 16)
        for (const auto& x : list) {
          if (x.IsScalar() && !x.Scalar().empty()) col.columns.push_back(x.Scalar());
          else cr.error_at(x, k, "expected a column name");
        }
      else
        cr.error_at(list, k, "expected a list of 2 to 16 column names");
    }
    col.scale = cr.number_or("scale", 1.0, config::between(-1e12, 1e12));
    col.offset = cr.number_or("offset", 0.0, config::between(-1e12, 1e12));
    col.raw_unit = cr.string_or("raw_unit", "");
    if (col.scale == 0.0) cr.error("scale", "a scale of 0 erases the channel");
    if (cr.has("from_pressure")) {
      // a barometer that logs pressure: value = source * scale + offset in this unit, then
      // the pressure altitude of the US 1976 atmosphere (as the model's barometer reads it)
      const std::string pu = cr.string("from_pressure");
      const std::pair<const char*, double> units[] = {{"Pa", 0.0208854342}, {"hPa", 2.08854342}, {"mbar", 2.08854342},
                                                      {"kPa", 20.8854342},  {"psf", 1.0},         {"psi", 144.0},
                                                      {"inHg", 70.7262}};
      for (const auto& [u, f] : units)
        if (pu == u) col.pressure_to_psf = f;
      col.pressure_unit = pu;
      if (col.pressure_to_psf == 0.0)
        cr.error("from_pressure", fmt::format("'{}' is not a pressure unit (one of: Pa, hPa, mbar, kPa, psf, psi, inHg)", pu));
    }
    ChannelSpec c = read_channel_spec(name, cr, names);  // the record's keys; finishes cr
    if (col.pressure_to_psf != 0.0) {
      if (c.sensor.quantity != Quantity::pressure_altitude)
        errors.add(map_path, node.Mark(), key + ".from_pressure",
                   "a pressure converts to a pressure_altitude channel (quantity: pressure_altitude)");
      else
        col.altitude_from_ft = c.to_model != 0.0 ? 1.0 / c.to_model : 1.0;  // the channel's unit from ft
    }
    if (c.sampling.rate_hz > 0.0)
      errors.add(map_path, node.Mark(), key + ".sampling", "an imported channel takes its samples from the log");
    col.channel = rec.channels.size();
    src.columns.push_back(col);
    rec.channels.push_back(std::move(c));
  }
}

// A row that cannot be read, kept aside with where it stood among the good rows: one
// outside every window is dropped (and listed), one inside it refused (the policy of
// docs/fitting.md, "Importing a logger file").
struct BadRow {
  int line, column;
  std::string key, message;
  std::size_t good_before;
};
// What one file gives: its good rows' times (its own clock, from `base`: the first
// row's epoch second, or its date's midnight; 0 for seconds and undated clocks) and
// values (one per column of the source), and its bad rows.
struct SourceRows {
  std::vector<double> t_raw;
  double base = 0.0;
  std::vector<std::vector<double>> vals;
  std::vector<BadRow> bad;
};

SourceRows read_rows(const Source& src, const std::string& map_path, const MapReader& r, ErrorList& errors) {
  const std::string& log_path = src.log_path;
  auto log_error = [&](int line, int column, const std::string& key, const std::string& msg) {
    config::ConfigError e;
    e.file = log_path;
    e.line = line;
    e.column = column;
    e.key_path = key;
    e.message = msg;
    errors.add(e);
  };
  SourceRows out;
  // a FIFO or a device would block the read for ever: only a regular file is a log
  if (std::error_code ec; fs::exists(log_path, ec) && !fs::is_regular_file(log_path, ec)) {
    log_error(0, 0, "(log)", fs::is_directory(log_path, ec) ? "is a folder; expected the logger's file"
                                                            : "is not a regular file (a FIFO, a device); expected the logger's file");
    throw config::ConfigException(errors);
  }
  std::unique_ptr<io::LineReader> in;
  try {
    in = std::make_unique<io::LineReader>(log_path);
  } catch (const io::error::base& e) {
    log_error(0, 0, "(log)", e.what());
    throw config::ConfigException(errors);
  }
  std::vector<Field> header, units;
  int line_no = 0;
  char* line = nullptr;
  // the reader's own failures (a line longer than its 16 MiB limit, a read error) are the
  // file's, with its line
  auto next = [&]() -> char* {
    try {
      return in->next_line();
    } catch (const io::error::base& e) {
      log_error(line_no + 1, 1, "(file)", e.what());
      throw config::ConfigException(errors);
    }
  };
  for (; line_no < src.header_lines; ++line_no) {
    line = next();
    if (!line) {
      log_error(line_no + 1, 0, "(header)", fmt::format("the file ends within its {} header lines", src.header_lines));
      throw config::ConfigException(errors);
    }
    std::string text = line;
    if (src.latin1) text = latin1_to_utf8(text);
    if (line_no + 1 == src.names_line) header = split(text, src.separator);
    if (line_no + 1 == src.units_line) units = split(text, src.separator);
  }
  auto column_of = [&](const std::string& name, const std::string& key) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i].text == name) return static_cast<int>(i);
    std::string list;
    for (std::size_t i = 0; i < header.size() && i < 30; ++i) list += (i ? ", " : "") + header[i].text;
    errors.add(map_path, r.mark(), src.prefix + key,
               fmt::format("{} (line {}) has no column '{}' (its columns: {})", log_path, src.names_line, name, list));
    return -1;
  };
  const int t_col = column_of(src.time_column, "time.column");
  const int k_col = src.time_format == TimeFormat::epoch_counter ? column_of(src.counter_column, "time.counter_column") : -2;
  std::vector<std::vector<int>> cols;  // per column, the header index of each column it reads
  for (const auto& c : src.columns) {
    const std::string key = "channels." + c.name + "." +
                            (c.combine == Column::Combine::single      ? "column"
                             : c.combine == Column::Combine::magnitude ? "magnitude_of"
                                                                       : "sum_of");
    cols.emplace_back();
    for (const std::string& name : c.columns) {
      const int i = column_of(name, key);
      cols.back().push_back(i);
      if (i >= 0 && !c.raw_unit.empty() && src.units_line > 0) {
        const std::string u = static_cast<std::size_t>(i) < units.size() ? units[static_cast<std::size_t>(i)].text : "";
        if (u != c.raw_unit)
          log_error(src.units_line,
                    static_cast<std::size_t>(i) < units.size() ? units[static_cast<std::size_t>(i)].column : 0,
                    src.prefix + "channels." + c.name + ".raw_unit",
                    fmt::format("column '{}' is in '{}' here, the map says '{}'", name, u, c.raw_unit));
      }
    }
  }
  if (!errors.empty()) throw config::ConfigException(errors);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr std::size_t max_bad_rows = 100'000;
  std::vector<double>& t_raw = out.t_raw;
  std::vector<std::vector<double>>& vals = out.vals;
  vals.assign(src.columns.size(), {});
  bool first_has_date = false;
  double day_shift = 0.0, prev_clock = nan, epoch0 = nan;
  long day0 = 0;
  auto row_error = [&](int l, int column, const std::string& key, const std::string& msg) {
    out.bad.push_back({l, column, src.prefix + key, msg, t_raw.size()});
  };
  while ((line = next()) != nullptr) {
    ++line_no;
    std::string text = line;
    if (text.empty() || text == "\r") continue;  // a blank line (often the last)
    if (errors.size() >= max_errors) break;
    if (out.bad.size() >= max_bad_rows) {
      log_error(line_no, 1, "(rows)", fmt::format("more than {} rows that cannot be read: is the map's format right?", max_bad_rows));
      break;
    }
    const std::vector<Field> f = split(text, src.separator);
    if (f.size() != header.size()) {
      row_error(line_no, 1, "(row)", fmt::format("{} fields; the header (line {}) has {}", f.size(), src.names_line, header.size()));
      continue;
    }
    double t = nan;
    const Field& tf = f[static_cast<std::size_t>(t_col)];
    if (src.time_format == TimeFormat::seconds) {
      double v;
      if (!parse_number(tf.text, src.decimal, v)) {
        row_error(line_no, tf.column, "time", fmt::format("'{}' is not a time in seconds", tf.text));
        continue;
      }
      t = v * src.time_scale;
    } else if (src.time_format == TimeFormat::epoch_counter) {
      double e, k;
      const Field& kf = f[static_cast<std::size_t>(k_col)];
      if (!parse_number(tf.text, src.decimal, e)) {
        row_error(line_no, tf.column, "time", fmt::format("'{}' is not epoch seconds", tf.text));
        continue;
      }
      if (!parse_number(kf.text, src.decimal, k) || k < 0) {
        row_error(line_no, kf.column, "time.counter_column", fmt::format("'{}' is not a sample counter", kf.text));
        continue;
      }
      // from the first row's epoch second: 1.7e9 s would keep only 0.2 us of the counter
      if (std::isnan(epoch0)) epoch0 = out.base = e;
      t = (e - epoch0) + k / src.counter_rate_hz;
    } else {
      bool has_date = false;
      double c;
      long day = 0;
      if (!parse_clock(tf.text, day, c, has_date)) {
        row_error(line_no, tf.column, "time",
                  fmt::format("'{}' is not a clock time (HH:MM:SS.fff, or YYYY-MM-DD HH:MM:SS.fff with a date "
                              "of the calendar)",
                              tf.text));
        continue;
      }
      if (t_raw.empty()) {
        first_has_date = has_date;
        day0 = day;
        out.base = has_date ? static_cast<double>(day0) * 86400.0 : 0.0;
      } else if (has_date != first_has_date) {
        row_error(line_no, tf.column, "time", "a clock time with a date among times without one, or the other way round");
        continue;
      }
      // without a date, a time far below the previous one is the next day
      if (has_date) day_shift = static_cast<double>(day - day0) * 86400.0;
      else if (!std::isnan(prev_clock) && c + day_shift < prev_clock - 43200.0) day_shift += 86400.0;
      t = c + day_shift;
      prev_clock = t;
    }
    if (!t_raw.empty() && !(t > t_raw.back())) {
      row_error(line_no, tf.column, "time",
                fmt::format("time {:.9g} s does not increase (the row before is at {:.9g} s)", t - t_raw.front(),
                            t_raw.back() - t_raw.front()));
      continue;
    }
    bool bad = false;
    std::vector<double> row(src.columns.size(), nan);
    for (std::size_t c = 0; c < src.columns.size() && !bad; ++c) {
      const Column& mc = src.columns[c];
      double acc = 0.0;
      bool missing = false;
      for (std::size_t k = 0; k < cols[c].size(); ++k) {
        const Field& cf = f[static_cast<std::size_t>(cols[c][k])];
        if (cf.text.empty()) {  // a missing sample (of any one axis or term: of the channel)
          missing = true;
          continue;
        }
        double v;
        if (!parse_number(cf.text, src.decimal, v)) {
          row_error(line_no, cf.column, "channels." + mc.name,
                    fmt::format("column '{}': '{}' is not a number (decimal mark '{}')", mc.columns[k], cf.text,
                                src.decimal));
          bad = true;
          break;
        }
        acc += mc.combine == Column::Combine::magnitude ? v * v : v;
      }
      if (bad || missing) continue;
      if (mc.combine == Column::Combine::magnitude) acc = std::sqrt(acc);
      row[c] = acc * mc.scale + mc.offset;
      if (mc.pressure_to_psf != 0.0) {
        const double p_psf = row[c] * mc.pressure_to_psf;
        if (!(p_psf > 0.0)) {
          row_error(line_no, f[static_cast<std::size_t>(cols[c][0])].column, "channels." + mc.name,
                    fmt::format("a pressure of {:g} {} is not a static pressure", row[c], mc.pressure_unit));
          bad = true;
          break;
        }
        row[c] = pressure_altitude_ft(p_psf) * mc.altitude_from_ft;
      }
    }
    if (bad) continue;
    t_raw.push_back(t);
    for (std::size_t c = 0; c < src.columns.size(); ++c) vals[c].push_back(row[c]);
    if (t_raw.size() > max_rows) {
      log_error(line_no, 1, "(rows)", fmt::format("more than {} rows: cut the file with window_s, or split it", max_rows));
      break;
    }
  }
  if (errors.empty() && t_raw.empty() && out.bad.empty()) log_error(line_no, 0, "(rows)", "no data rows after the header");
  if (errors.empty() && t_raw.empty())
    log_error(out.bad.front().line, out.bad.front().column, out.bad.front().key,
              out.bad.front().message + " (and no row of the file can be read)");
  if (!errors.empty()) throw config::ConfigException(errors);
  return out;
}

ImportResult import_unguarded(const std::string& log_path, const std::string& map_path, bool map_only = false) {
  ErrorList errors;
  ImportResult out;
  TestRecord& rec = out.record;
  const auto root = config::load_yaml_file(map_path, errors);
  if (!root) throw config::ConfigException(errors);
  MapReader r(*root, "", map_path, errors);
  ModelNames names;
  std::vector<std::pair<std::string, YAML::Node>> channel_nodes;
  MapFile m = read_map(r, map_path, rec, names, channel_nodes);
  m.sources.front().log_path = log_path;
  read_channels(channel_nodes, m.sources.front(), rec, names, map_path, errors);
  // docs/fitting.md "Importing a logger file": other files logged beside it on the same
  // clock (a flight computer's barometer file beside its IMU's), each with its own layout,
  // time column and channels, joined on time
  if (const auto j = r.optional_node("join")) {
    if (!j->IsSequence() || j->size() == 0 || j->size() > 8) {
      r.error_at(*j, "join", "expected a list of 1 to 8 files: {file, format, time, time_offset_s, channels}");
    } else {
      for (std::size_t k = 0; k < j->size(); ++k) {
        const std::string prefix = fmt::format("join[{}]", k);
        MapReader jr((*j)[k], prefix, map_path, errors);
        if (!jr.valid()) continue;
        Source src;
        src.prefix = prefix + ".";
        const std::string file = jr.string("file");
        if (!file.empty())
          src.log_path = (fs::path(file).is_absolute() ? fs::path(file) : fs::path(map_path).parent_path() / file)
                             .lexically_normal()
                             .string();
        read_layout(jr, src);
        src.offset_s = jr.number_or("time_offset_s", 0.0, config::between(-86400.0, 86400.0));
        std::vector<std::pair<std::string, YAML::Node>> nodes;
        if (const auto ch = jr.optional_node("channels"); ch && ch->IsMap() && ch->size() > 0)
          for (const auto& kv : *ch) nodes.push_back({kv.first.as<std::string>(), kv.second});
        else
          jr.error("channels", "expected a mapping of channel name to {column, scale, offset, and the record's channel keys}");
        jr.finish();
        read_channels(nodes, src, rec, names, map_path, errors);
        if (!file.empty()) m.sources.push_back(std::move(src));
      }
    }
  }
  // scalar observations from elsewhere (a peak logger's readout, tracking): as record.yaml's
  rec.observations = read_observations(r, names, true);
  r.finish();
  if (!m.release_channel.empty()) {
    const int c = rec.channel_index(m.release_channel);
    if (c < 0)
      errors.add(map_path, r.mark(), "release.channel", fmt::format("'{}' is not a channel of the map", m.release_channel));
    else if (rec.channels[static_cast<std::size_t>(c)].sensor.quantity != Quantity::specific_force)
      errors.add(map_path, r.mark(), "release.channel",
                 fmt::format("'{}' is not a specific force: the release is the free fall of |f|", m.release_channel));
  }
  if (!errors.empty()) throw config::ConfigException(errors);
  if (map_only) return out;  // `icarus check MAP`: the map and its case, no log read

  // ---- the log files
  for (std::size_t k = 1; k < m.sources.size(); ++k) out.joined.push_back(m.sources[k].log_path);
  std::vector<SourceRows> rows;
  for (const Source& src : m.sources) rows.push_back(read_rows(src, map_path, r, errors));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.rows_read = 0;
  for (const SourceRows& sr : rows) out.rows_read += sr.t_raw.size();

  // record time: from the main file's first row read; a joined file's rows on the same
  // clock (its base's difference is exact: whole seconds), moved by its time_offset_s
  const SourceRows& main = rows.front();
  std::vector<std::vector<double>> t_src(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double shift = rows[k].base - main.base;
    for (const double t : rows[k].t_raw) t_src[k].push_back((shift + (t - main.t_raw.front())) + m.sources[k].offset_s);
  }
  // one row per instant of any file (the same instant within 1 ns: one row), a channel
  // empty where its file has no sample
  std::vector<double> t_rec;
  std::vector<std::vector<double>> vals(rec.channels.size());
  {
    std::vector<std::size_t> next(rows.size(), 0);
    for (;;) {
      double t = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (next[k] < t_src[k].size()) t = std::min(t, t_src[k][next[k]]);
      if (std::isinf(t)) break;
      t_rec.push_back(t);
      for (auto& v : vals) v.push_back(nan);
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (next[k] < t_src[k].size() && t_src[k][next[k]] <= t + 1e-9) {
          for (std::size_t c = 0; c < m.sources[k].columns.size(); ++c)
            vals[m.sources[k].columns[c].channel].back() = rows[k].vals[c][next[k]];
          ++next[k];
        }
      if (t_rec.size() > max_rows) {
        errors.add(map_path, r.mark(), "join", fmt::format("more than {} rows joined: cut the files with window_s", max_rows));
        throw config::ConfigException(errors);
      }
    }
  }
  using Anchor = MapFile::WindowEnd::Anchor;
  const bool numeric_window = m.window && m.window->first.anchor == Anchor::time && m.window->second.anchor == Anchor::time;
  auto in_numeric_window = [&](double t) {
    return !numeric_window || (t >= m.window->first.offset_s && t <= m.window->second.offset_s);
  };

  // the release: the free fall of |f| (docs/fitting.md), within a numeric window, else
  // anywhere in the log
  if (!m.release_channel.empty()) {
    const std::size_t c = static_cast<std::size_t>(rec.channel_index(m.release_channel));
    const double to_g = rec.channels[c].to_model;
    std::vector<double> g(t_rec.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = in_numeric_window(t_rec[i]) ? std::abs(vals[c][i] * to_g) : nan;
    out.release_s = detect_release(t_rec, g, m.release_threshold_g, m.release_hold_s, m.release_spike_s, m.release_onset_g);
    if (!out.release_s)
      errors.add(map_path, r.mark(), "release",
                 fmt::format("no release found: |{}| never stays below {:g} g for {:g} s (spikes up to {:g} s "
                             "tolerated){}",
                             m.release_channel, m.release_threshold_g, m.release_hold_s, m.release_spike_s,
                             numeric_window ? " in window_s" : ""));
    // the record's time from the release (its time zero, as the case's): the windows
    // of its observations and of a fit are then times after the release, which a user
    // knows before the import finds where in the log it lies
  }
  // the window's ends in record time
  std::optional<std::pair<double, double>> window;
  if (m.window && errors.empty()) {
    auto resolve = [&](const MapFile::WindowEnd& e, const std::string& key) -> std::optional<double> {
      if (e.anchor == Anchor::time) return e.offset_s;
      if (e.anchor == Anchor::release) {
        if (m.release_channel.empty()) {
          errors.add(map_path, r.mark(), key, fmt::format("'{}': the map has no release: block to find it", e.text));
          return std::nullopt;
        }
        return *out.release_s + e.offset_s;
      }
      const int c = rec.channel_index(e.channel);
      if (c < 0) {
        errors.add(map_path, r.mark(), key, fmt::format("'{}': '{}' is not a channel of the map", e.text, e.channel));
        return std::nullopt;
      }
      // the largest |value| (after the release when there is one)
      double best = -1.0, at = nan;
      for (std::size_t i = 0; i < t_rec.size(); ++i) {
        const double v = std::abs(vals[static_cast<std::size_t>(c)][i]);
        if (std::isnan(v) || (out.release_s && t_rec[i] < *out.release_s)) continue;
        if (v > best) best = v, at = t_rec[i];
      }
      if (std::isnan(at)) {
        errors.add(map_path, r.mark(), key, fmt::format("'{}': channel '{}' has no sample", e.text, e.channel));
        return std::nullopt;
      }
      return at + e.offset_s;
    };
    const auto from = resolve(m.window->first, "window_s"), to = resolve(m.window->second, "window_s");
    if (from && to) {
      if (!(*to > *from))
        errors.add(map_path, r.mark(), "window_s",
                   fmt::format("from {} ({:.4g} s) to {} ({:.4g} s): the end is not after the start", m.window->first.text,
                               *from, m.window->second.text, *to));
      else
        window = std::make_pair(*from, *to);
    }
  }
  if (!errors.empty()) throw config::ConfigException(errors);

  // the rows that cannot be read: dropped outside the window, refused inside it (each
  // placed among its own file's good rows)
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::vector<double>& tk = t_src[k];
    for (const BadRow& b : rows[k].bad) {
      bool outside = false;
      if (window) {
        const bool after_all = b.good_before == tk.size(), before_all = b.good_before == 0;
        const double t_prev = before_all ? -1e300 : tk[b.good_before - 1];
        const double t_next = after_all ? 1e300 : tk[b.good_before];
        outside = t_next < window->first || t_prev > window->second;
      }
      config::ConfigError e;
      e.file = m.sources[k].log_path;
      e.line = b.line;
      e.column = b.column;
      e.key_path = b.key;
      if (outside) {
        out.dropped.push_back(fmt::format("{}:{}:{}: {}: {}", e.file, b.line, b.column, b.key, b.message));
      } else if (errors.size() < max_errors) {
        e.message = b.message + (window ? " (inside window_s)" : " (a row outside a window_s would be dropped)");
        errors.add(e);
      }
    }
  }
  if (!errors.empty()) throw config::ConfigException(errors);

  rec.values.assign(rec.channels.size(), {});
  const double shift = out.release_s ? *out.release_s : 0.0;
  for (std::size_t i = 0; i < t_rec.size(); ++i) {
    const double t = t_rec[i];
    if (window && (t < window->first || t > window->second)) continue;
    rec.t_s.push_back(t - shift);
    for (std::size_t c = 0; c < rec.channels.size(); ++c) rec.values[c].push_back(vals[c][i]);
  }
  out.rows_kept = rec.t_s.size();
  if (window) out.window_s = window;
  if (rec.t_s.empty()) {
    errors.add(map_path, r.mark(), "window_s", fmt::format("keeps none of the {} rows (record time {:g} to {:g} s)",
                                                           t_rec.size(), 0.0, t_rec.back()));
    throw config::ConfigException(errors);
  }
  for (const Source& src : m.sources)
    for (const Column& col : src.columns)
      if (std::none_of(rec.values[col.channel].begin(), rec.values[col.channel].end(),
                       [](double v) { return !std::isnan(v); }))
        errors.add(map_path, r.mark(), src.prefix + "channels." + col.name,
                   fmt::format("column '{}' of {} holds no sample in the rows kept", fmt::join(col.columns, "', '"),
                               src.log_path));
  if (!errors.empty()) throw config::ConfigException(errors);
  return out;
}
}  // namespace

ImportResult import_log(const std::string& log_path, const std::string& map_path) {
  return config::with_yaml_errors(map_path, [&] { return import_unguarded(log_path, map_path); });
}

void check_import_map(const std::string& map_path) {
  config::with_yaml_errors(map_path, [&] { return import_unguarded("", map_path, true); });
}

}  // namespace icarus::fit
