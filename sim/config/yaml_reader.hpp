#pragma once
// Strict YAML reading with collected errors. Every error carries file, line, column
// and the key path; unknown keys, missing keys and wrong types are all reported, then
// the caller decides (the command line exits with status 2).
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/core/frames.hpp"

namespace icarus::config {

struct ConfigError {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based
  std::string key_path;
  std::string message;
  std::string format() const;  // "file:line:col: key.path: message"
};

class ErrorList {
 public:
  void add(const std::string& file, const YAML::Mark& mark, const std::string& path,
           const std::string& message);
  void add(ConfigError e) { errors_.push_back(std::move(e)); }
  bool empty() const { return errors_.empty(); }
  std::size_t size() const { return errors_.size(); }
  const std::vector<ConfigError>& errors() const { return errors_; }
  std::string format() const;  // one error per line

 private:
  std::vector<ConfigError> errors_;
};

// Thrown by the loaders when the collected list is not empty.
class ConfigException : public std::runtime_error {
 public:
  explicit ConfigException(ErrorList e) : std::runtime_error(e.format()), errors_(std::move(e)) {}
  const ErrorList& errors() const { return errors_; }

 private:
  ErrorList errors_;
};

// Runs a loader; a yaml-cpp exception that escapes it (a conversion the loader did not
// guard) becomes a ConfigError at its position instead of an abort.
template <class F>
auto with_yaml_errors(const std::string& path, F&& load) {
  try {
    return load();
  } catch (const YAML::Exception& e) {
    ErrorList errors;
    errors.add(path, e.mark, "(file)", e.msg);
    throw ConfigException(std::move(errors));
  }
}

// Loads a YAML file strictly: a syntax error, a folder or special file, a file over 16 MiB,
// a second document, a duplicate key or a non-scalar key each become a ConfigError with
// its position (yaml-cpp itself keeps the first of duplicate keys silently).
std::optional<YAML::Node> load_yaml_file(const std::string& path, ErrorList& errors);

// The scalar at key of a mapping, or "" (a const yaml-cpp node throws InvalidNode when
// a missing key is asked for its type: this never does).
std::string scalar_at(const YAML::Node& map, const std::string& key);

struct Range {
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const;
  // The same range in a file's unit, when a value in it times `factor` is what is checked.
  Range in_file_unit(double factor) const {
    Range r = *this;
    if (factor == 1.0) return r;
    if (r.lo > -1e300) r.lo /= factor;
    if (r.hi < 1e300) r.hi /= factor;
    return r;
  }
};
inline Range positive() { return Range{0.0, 1e300, true, false}; }
inline Range non_negative() { return Range{0.0, 1e300, false, false}; }
inline Range between(double lo, double hi) { return Range{lo, hi, false, false}; }

// SI keys (docs/configuration.md "Units"): the loader asks for a key in its imperial
// unit (`length_ft`, `weight_lbf`), and a file may give it in SI instead, the unit in
// the key's suffix deciding (`length_m`, `mass_kg`): the SI twin of an imperial key and
// the factor from the SI unit to the imperial one, or nullopt when it has none.
struct UnitTwin {
  std::string si_key;
  double si_to_imperial = 1.0;
};
std::optional<UnitTwin> si_twin(const std::string& imperial_key);

// A view of one YAML mapping. Reading a key marks it used; finish() reports the rest
// as unknown. Missing or ill-typed values record an error and return a neutral value
// so that reading goes on and every error is collected. A key the file gives in SI
// (si_twin) is read under its own name and converted on load: every number read
// through it, and through a mapping it holds (`inertia_kg_m2`, `attach_points_m`), is
// in the imperial unit the loader asked for; messages name the key as the file spells
// it and state ranges in its unit.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string path, const std::string& file, ErrorList& errors);
  ~MapReader() = default;
  MapReader(const MapReader&) = default;

  bool valid() const { return valid_; }
  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  ErrorList& errors() const { return *errors_; }
  YAML::Mark mark() const { return node_.Mark(); }
  std::string key_path(const std::string& key) const {
    const std::string k = file_key(key);
    return path_.empty() ? k : path_ + "." + k;
  }
  // The spelling of key in the file (its SI twin when that is what the file has), and
  // the factor from that key's unit to the one the loader asked for.
  std::string file_key(const std::string& key) const { return resolve(key).key; }
  double unit_factor(const std::string& key) const { return resolve(key).factor; }

  double number(const std::string& key, Range r = {});
  double number_or(const std::string& key, double fallback, Range r = {});
  // A count, a line number, a seed: a number as number() reads it that must be whole
  // (2.5 starts or 1e3.5 iterations are refused, not truncated: issue 33).
  double whole_number(const std::string& key, Range r = {});
  double whole_number_or(const std::string& key, double fallback, Range r = {});
  std::string string(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  Vec3 vec3(const std::string& key);
  std::vector<double> numbers(const std::string& key, std::size_t min_size = 1);
  MapReader map(const std::string& key);
  std::optional<MapReader> optional_map(const std::string& key);
  // The raw node (marked used), or an error when missing.
  YAML::Node node(const std::string& key);
  std::optional<YAML::Node> optional_node(const std::string& key);

  // Every key of the mapping, in file order (a block whose keys are names: attachment
  // points, say).
  std::vector<std::string> keys() const;

  void error(const std::string& key, const std::string& message) const;
  void error_at(const YAML::Node& n, const std::string& key, const std::string& message) const;
  void finish();  // unknown keys, and a key given both in SI and in imperial

 private:
  struct Resolved {
    std::string key;
    double factor = 1.0;
  };
  Resolved resolve(const std::string& key) const;
  YAML::Node node_;
  std::string path_;
  std::string file_;
  ErrorList* errors_;
  std::set<std::string> used_;
  bool valid_ = false;
  double scale_ = 1.0;  // a mapping held by an SI key: its numbers' factor
};

// Reads a scalar number at node n (path for messages). Returns nullopt and records.
std::optional<double> read_number(const YAML::Node& n, const std::string& path,
                                  const std::string& file, ErrorList& errors);
// A list of numbers; nested lists (for table values) via read_nested.
std::optional<std::vector<double>> read_numbers(const YAML::Node& n, const std::string& path,
                                                const std::string& file, ErrorList& errors);
// Flattens a nested list of the given shape (row-major); reports shape errors.
std::optional<std::vector<double>> read_nested(const YAML::Node& n, const std::vector<std::size_t>& shape,
                                               const std::string& path, const std::string& file,
                                               ErrorList& errors);

// A file's `schema` against the one the reader expects (empty: not checked here). Another
// icarus schema is a file of another kind given by mistake (a record where a case is
// expected): one error that says what the file is and what reads it, and it throws
// ConfigException with the errors so far, instead of a cascade of missing keys. An
// unknown word is an error and the reading goes on.
void expect_schema(MapReader& r, const std::string& expected);

}  // namespace icarus::config
