#include "libgeom/core/json_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gisim::core {

namespace {

using nlohmann::json;

const json& empty_object() {
  static const json empty = json::object();
  return empty;
}

std::string missing_text() { return "(missing)"; }

}  // namespace

std::string brief(const json& value) {
  std::string s = value.is_discarded() ? missing_text() : value.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

std::string field_message(const std::string& file, const std::string& path, const json& value,
                          const std::string& allowed) {
  return file + ": field '" + path + "' = " + brief(value) + ": " + allowed;
}

std::string Range::text() const {
  std::ostringstream s;
  s << (lo_open ? "(" : "[") << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
  return s.str();
}

bool Range::contains(double x) const { return std::isfinite(x) && x >= lo && x <= hi && !(lo_open && x == lo); }

Range positive(const std::string& unit, double hi) { return Range{0, hi, unit, true}; }
Range between(double lo, double hi, const std::string& unit) { return Range{lo, hi, unit, false}; }

namespace {

// Where the parser is, for messages: one frame per open object or array.
struct OpenValue {
  bool object = false;
  std::string path;            // of this object or array ("" for the root)
  std::set<std::string> keys;  // object: keys seen so far
  std::string key;             // object: the key whose value comes next
  bool repeated = false;       // object: that key was seen before
  std::size_t index = 0;       // array: the index of the element that comes next
};

std::string child_path(const OpenValue& v) {
  if (!v.object) return v.path + "[" + std::to_string(v.index) + "]";
  return v.path.empty() ? v.key : v.path + "." + v.key;
}

// Deeper nesting than any gisim file has; bounds the recursion of everything that walks a value.
constexpr std::size_t kMaxDepth = 256;

}  // namespace

json parse_json(const std::string& text, const std::string& file) {
  std::vector<OpenValue> open;
  const auto value_done = [&](const json& parsed) {
    if (open.empty()) return;
    OpenValue& parent = open.back();
    if (parent.object && parent.repeated)
      throw InputError(
          field_message(file, child_path(parent), parsed, "repeats a key of this object; each key may appear once"));
    if (!parent.object) ++parent.index;
  };
  const auto start = [&](bool object) {
    if (open.size() >= kMaxDepth)
      throw InputError(file + ": invalid JSON: nested deeper than " + std::to_string(kMaxDepth) + " levels");
    OpenValue v;
    v.object = object;
    v.path = open.empty() ? std::string() : child_path(open.back());
    open.push_back(std::move(v));
  };
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        start(true);
        break;
      case json::parse_event_t::array_start:
        start(false);
        break;
      case json::parse_event_t::key: {
        OpenValue& o = open.back();
        o.key = parsed.get<std::string>();
        o.repeated = !o.keys.insert(o.key).second;
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        open.pop_back();
        value_done(parsed);
        break;
      case json::parse_event_t::value:
        value_done(parsed);
        break;
    }
    return true;
  };
  try {
    return json::parse(text, track);
  } catch (const json::out_of_range& e) {
    // A number beyond double (1e400): name the field it was meant for.
    std::string what = e.what(), token = "(a number)";
    const auto quote = what.find('\'');
    if (quote != std::string::npos && what.back() == '\'') token = what.substr(quote + 1, what.size() - quote - 2);
    const std::string path = open.empty() ? std::string("(root)") : child_path(open.back());
    throw InputError(file + ": field '" + path + "' = " + token +
                     ": must be a number within the range of a double (about 1.8e308)");
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(file + ": invalid JSON: " + what);
  }
}

json load_json(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return parse_json(text.str(), path);
}

JsonReader::JsonReader(const json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {
  if (!value.is_object())
    throw InputError(field_message(file_, path_.empty() ? "(root)" : path_, value, "must be a JSON object"));
}

std::string JsonReader::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool JsonReader::has(const std::string& key) const { return value_->contains(key); }

void JsonReader::fail(const std::string& key, const json& value, const std::string& allowed) const {
  throw InputError(field_message(file_, path_of(key), value, allowed));
}

void JsonReader::fail(const std::string& key, const std::string& allowed) const {
  fail(key, has(key) ? value_->at(key) : json(json::value_t::discarded), allowed);
}

const json& JsonReader::required(const std::string& key, const std::string& what) {
  known_.insert(key);
  if (!has(key)) fail(key, "required: " + what);
  return value_->at(key);
}

const json& JsonReader::value(const std::string& key) { return required(key, "a value"); }

double JsonReader::number(const std::string& key, const Range& range) {
  const json& v = required(key, "a number in " + range.text());
  if (!v.is_number()) fail(key, "must be a number in " + range.text());
  const double x = v.get<double>();
  if (!range.contains(x)) fail(key, "allowed " + range.text());
  return x;
}

double JsonReader::number(const std::string& key, double fallback, const Range& range) {
  known_.insert(key);
  return has(key) ? number(key, range) : fallback;
}

long JsonReader::integer(const std::string& key, long lo, long hi) {
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const json& v = required(key, allowed);
  if (!v.is_number_integer()) fail(key, "must be " + allowed);
  // Unsigned values beyond long would wrap: compare as double first.
  if (v.get<double>() < double(lo) || v.get<double>() > double(hi)) fail(key, "must be " + allowed);
  return v.get<long>();
}

long JsonReader::integer(const std::string& key, long fallback, long lo, long hi) {
  known_.insert(key);
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  known_.insert(key);
  if (!has(key)) return fallback;
  const json& v = value_->at(key);
  if (!v.is_boolean()) fail(key, "must be true or false");
  return v.get<bool>();
}

std::string JsonReader::text(const std::string& key) {
  const json& v = required(key, "a non-empty string");
  if (!v.is_string() || v.get<std::string>().empty()) fail(key, "must be a non-empty string");
  return v.get<std::string>();
}

std::string JsonReader::text(const std::string& key, const std::string& fallback) {
  known_.insert(key);
  return has(key) ? text(key) : fallback;
}

namespace {
std::string one_of(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "one of: " + list;
}
}  // namespace

std::string JsonReader::choice(const std::string& key, const std::vector<std::string>& allowed) {
  const json& v = required(key, one_of(allowed));
  if (v.is_string())
    for (const auto& a : allowed)
      if (v.get<std::string>() == a) return a;
  fail(key, "must be " + one_of(allowed));
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  known_.insert(key);
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<double> JsonReader::numbers(const std::string& key, std::size_t n, const Range& range) {
  const std::string count = n ? std::to_string(n) : std::string("one or more");
  const std::string allowed =
      "an array of " + count + " numbers" +
      (range.lo == -HUGE_VAL && range.hi == HUGE_VAL ? std::string(" (finite)") : " in " + range.text());
  const json& v = required(key, allowed);
  if (!v.is_array() || (n ? v.size() != n : v.empty())) fail(key, "must be " + allowed);
  std::vector<double> out;
  out.reserve(v.size());
  for (const json& x : v) {
    if (!x.is_number() || !range.contains(x.get<double>())) fail(key, "must be " + allowed);
    out.push_back(x.get<double>());
  }
  return out;
}

Eigen::Vector3d JsonReader::vector3(const std::string& key, const Range& range) {
  const std::vector<double> x = numbers(key, 3, range);
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

Eigen::Vector3d JsonReader::vector3(const std::string& key, const Eigen::Vector3d& fallback, const Range& range) {
  known_.insert(key);
  return has(key) ? vector3(key, range) : fallback;
}

Eigen::Vector3d JsonReader::unit_vector(const std::string& key) {
  const Eigen::Vector3d v = vector3(key);
  if (!std::isfinite(v.norm()) || std::abs(v.norm() - 1) > 1e-3)
    fail(key, "must be a unit vector (length 1 within 1e-3)");
  return v.normalized();
}

Eigen::Vector3d JsonReader::direction(const std::string& key) {
  const Eigen::Vector3d v = vector3(key);
  // Scale first: the norm of [1e300, 1e300, 0] overflows, of [1e-200, 0, 0] underflows.
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0)) fail(key, "must be a non-zero direction");
  const Eigen::Vector3d scaled = v / largest;
  return scaled / scaled.norm();
}

std::vector<std::vector<double>> JsonReader::rows(const std::string& key, std::size_t min_rows, std::size_t max_rows,
                                                  std::size_t n, const Range& range) {
  const json& v = array(key, min_rows, max_rows);
  const std::string allowed =
      "must be an array of " + std::to_string(n) + " numbers" +
      (range.lo == -HUGE_VAL && range.hi == HUGE_VAL ? std::string(" (finite)") : " in " + range.text());
  std::vector<std::vector<double>> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string row = path_of(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_array() || v[i].size() != n) throw InputError(field_message(file_, row, v[i], allowed));
    std::vector<double> x;
    for (const json& e : v[i]) {
      if (!e.is_number() || !range.contains(e.get<double>()))
        throw InputError(field_message(file_, row, v[i], allowed));
      x.push_back(e.get<double>());
    }
    out.push_back(std::move(x));
  }
  return out;
}

std::vector<std::string> JsonReader::texts(const std::string& key) {
  const json& v = required(key, "an array of non-empty strings");
  if (!v.is_array()) fail(key, "must be an array of non-empty strings");
  std::vector<std::string> out;
  for (const json& s : v) {
    if (!s.is_string() || s.get<std::string>().empty()) fail(key, "must be an array of non-empty strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

JsonReader JsonReader::object(const std::string& key) {
  const json& v = required(key, "an object");
  if (!v.is_object()) fail(key, "must be a JSON object");
  return JsonReader(v, file_, path_of(key));
}

JsonReader JsonReader::object_or_empty(const std::string& key) {
  known_.insert(key);
  return has(key) ? object(key) : JsonReader(empty_object(), file_, path_of(key));
}

const json& JsonReader::array(const std::string& key, std::size_t min_size, std::size_t max_size) {
  std::string allowed = "an array of " + std::to_string(min_size) +
                        (max_size == SIZE_MAX   ? std::string(" or more")
                         : max_size == min_size ? std::string()
                                                : " to " + std::to_string(max_size)) +
                        " entries";
  const json& v = required(key, allowed);
  if (!v.is_array() || v.size() < min_size || v.size() > max_size) fail(key, "must be " + allowed);
  return v;
}

std::vector<JsonReader> JsonReader::objects(const std::string& key, std::size_t min_size, std::size_t max_size) {
  const json& v = array(key, min_size, max_size);
  std::vector<JsonReader> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out.emplace_back(v[i], file_, path_of(key) + "[" + std::to_string(i) + "]");
  return out;
}

void JsonReader::finish() const {
  for (auto it = value_->begin(); it != value_->end(); ++it)
    if (!known_.count(it.key())) {
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      fail(it.key(), it.value(), "unknown key; allowed here: " + (list.empty() ? std::string("none") : list));
    }
}

}  // namespace gisim::core
