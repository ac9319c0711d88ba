#pragma once
// Strict reading of every JSON input of the gisim tools. A JsonReader wraps one JSON object of
// one file: its typed getters check type and range, remember every key they were asked for
// (present or not), and finish() reports any key nobody asked for, so unknown keys are found
// without hand-kept lists. Every error has one format:
//   FILE: field 'a.b' = VALUE: what is allowed
// and is thrown as core::InputError (a std::runtime_error), which the tools turn into a
// one-line message and exit code 1.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace gisim::core {

/// Bad input: a one-line message naming the file, the field, the value and what is allowed.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses `path` as JSON. Throws InputError "PATH: ..." when it cannot be read (missing, a
/// folder) or is not valid JSON, and "PATH: field 'a.b' = VALUE: ..." for a number out of
/// double range (1e400) or a key repeated in one object (last-wins would silently drop a
/// value).
nlohmann::json load_json(const std::string& path);

/// Parses `text` (from `file`, for messages) with the same rules as load_json.
nlohmann::json parse_json(const std::string& text, const std::string& file);

/// A closed or half-open interval of allowed numbers, with the unit shown in messages.
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  std::string unit;
  bool lo_open = false;  ///< lo itself is not allowed (e.g. a positive length)
  /// "(0, 1] m", "[1e-14, 0.01]".
  std::string text() const;
  bool contains(double x) const;
};
/// (0, hi] with a unit.
Range positive(const std::string& unit = "", double hi = HUGE_VAL);
/// [lo, hi] with a unit.
Range between(double lo, double hi, const std::string& unit = "");

/// Shortens a JSON value for messages (at most about 60 characters).
std::string brief(const nlohmann::json& value);

class JsonReader {
 public:
  /// `value` must be a JSON object and outlive the reader; `path` is this object's field path
  /// inside the file ("" for the root, "stomach.sections[3]").
  JsonReader(const nlohmann::json& value, std::string file, std::string path = "");

  bool has(const std::string& key) const;

  /// Required number in `range`; the optional form returns `fallback` when the key is absent.
  double number(const std::string& key, const Range& range);
  double number(const std::string& key, double fallback, const Range& range);
  /// Required / optional integer in [lo, hi].
  long integer(const std::string& key, long lo, long hi);
  long integer(const std::string& key, long fallback, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  /// Non-empty string; the optional form returns `fallback` when the key is absent.
  std::string text(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  /// One of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  /// Three finite numbers (optionally each in `range`).
  Eigen::Vector3d vector3(const std::string& key, const Range& range = {});
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback, const Range& range = {});
  /// Three finite numbers of length 1 within 1e-3 (files written with few digits pass),
  /// returned normalised.
  Eigen::Vector3d unit_vector(const std::string& key);
  /// Any non-zero finite 3-vector, returned normalised (overflow to zero length is an error).
  Eigen::Vector3d direction(const std::string& key);
  /// `n` numbers (n = 0: any count >= 1), each in `range`.
  std::vector<double> numbers(const std::string& key, std::size_t n, const Range& range = {});
  /// An array of [min_rows, max_rows] rows, each an array of `n` numbers in `range`
  /// (a polyline, a list of points); errors name the row ("key[i]").
  std::vector<std::vector<double>> rows(const std::string& key, std::size_t min_rows, std::size_t max_rows,
                                        std::size_t n, const Range& range = {});
  /// A list of non-empty strings (possibly empty).
  std::vector<std::string> texts(const std::string& key);

  /// Required sub-object; object_or_empty gives an empty object when absent.
  JsonReader object(const std::string& key);
  JsonReader object_or_empty(const std::string& key);
  /// Required array of objects with a size in [min_size, max_size].
  std::vector<JsonReader> objects(const std::string& key, std::size_t min_size, std::size_t max_size = SIZE_MAX);
  /// Required array with a size in [min_size, max_size], elements unchecked.
  const nlohmann::json& array(const std::string& key, std::size_t min_size, std::size_t max_size = SIZE_MAX);
  /// The raw value of a required key, marked as read.
  const nlohmann::json& value(const std::string& key);

  /// Throws for the first key nobody asked for, listing the keys this object knows.
  void finish() const;
  /// Throws "FILE: field 'PATH.key' = VALUE: allowed".
  [[noreturn]] void fail(const std::string& key, const std::string& allowed) const;
  /// The same for a value that is not (or not only) the key's own.
  [[noreturn]] void fail(const std::string& key, const nlohmann::json& value, const std::string& allowed) const;

  /// "a.b.key" for messages.
  std::string path_of(const std::string& key) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// The object itself.
  const nlohmann::json& source() const { return *value_; }

 private:
  const nlohmann::json& required(const std::string& key, const std::string& what);

  const nlohmann::json* value_;
  std::string file_, path_;
  std::set<std::string> known_;
};

/// "FILE: field 'path' = VALUE: allowed", the one message format, for checks outside a reader.
std::string field_message(const std::string& file, const std::string& path, const nlohmann::json& value,
                          const std::string& allowed);

}  // namespace gisim::core
