#pragma once
// The input-error contract of the three tools, checked on the real binaries: a bad input file
// gives exit status 1 and exactly one line "<tool>: error: MESSAGE" on stderr, where MESSAGE is
//   FILE: field 'a.b' = VALUE: what is allowed        (a field of a readable JSON file), or
//   FILE: cannot open the file | FILE: is a folder, not a JSON file | FILE: invalid JSON: ...
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

namespace gisim::test {

struct ToolRun {
  int status = -1;
  std::string err;  ///< stderr
};

/// Runs `command` with stdout discarded and stderr captured (through `scratch`).
inline ToolRun run_tool(const std::string& command, const std::string& scratch) {
  const int raw = std::system((command + " > /dev/null 2> '" + scratch + "'").c_str());
  std::ifstream in(scratch);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, std::string(std::istreambuf_iterator<char>(in), {})};
}

inline std::string regex_escape(const std::string& s) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(s, special, R"(\$&)");
}

/// The message of a one-line error, or "" (with a test failure) when the run broke the contract.
inline std::string one_line_error(const ToolRun& r, const std::string& row) {
  EXPECT_EQ(r.status, 1) << row << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << row << ": " << r.err;
  const auto at = r.err.find("error: ");
  EXPECT_NE(at, std::string::npos) << row << ": " << r.err;
  if (at == std::string::npos) return "";
  std::string m = r.err.substr(at + 7);
  if (!m.empty() && m.back() == '\n') m.pop_back();
  return m;
}

/// A field error "FILE: field 'PATH' = VALUE: ALLOWED" whose ALLOWED part contains `allowed`.
inline void expect_field_error(const ToolRun& r, const std::string& row, const std::string& file,
                               const std::string& path, const std::string& allowed) {
  const std::string m = one_line_error(r, row);
  EXPECT_TRUE(
      std::regex_match(m, std::regex("^" + regex_escape(file) + ": field '" + regex_escape(path) + "' = .+: .+$")))
      << row << ": " << m;
  EXPECT_NE(m.find(allowed), std::string::npos) << row << ": '" << allowed << "' missing in: " << m;
}

/// A file-level error "FILE: WHAT" with WHAT matching `what` (a regex).
inline void expect_file_error(const ToolRun& r, const std::string& row, const std::string& file,
                              const std::string& what) {
  const std::string m = one_line_error(r, row);
  EXPECT_TRUE(std::regex_match(m, std::regex("^" + regex_escape(file) + ": " + what + "$"))) << row << ": " << m;
}

/// A JSON text with one more `"key": value` pair at the start of the root object (a repeated
/// key or a number no double holds cannot be built with nlohmann::json).
inline std::string with_leading_member(const std::string& json_text, const std::string& member) {
  const auto brace = json_text.find('{');
  return json_text.substr(0, brace + 1) + member + ", " + json_text.substr(brace + 1);
}

}  // namespace gisim::test
