// core::JsonReader and core::parse_json: the exact one-line messages, repeated keys and numbers
// beyond double named by their field path, directions that overflow or underflow a norm.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "libgeom/core/json_reader.hpp"

using namespace gisim::core;
using nlohmann::json;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(JsonReader, RepeatedKeysAndHugeNumbersNameTheirFieldPath) {
  EXPECT_EQ(error_of([] { parse_json(R"({"a": [{"b": 1}, {"c": 1, "b": 2, "c": [3]}]})", "f.json"); }),
            "f.json: field 'a[1].c' = [3]: repeats a key of this object; each key may appear once");
  EXPECT_EQ(error_of([] { parse_json(R"({"a": {"b": [1, 2, 1e400]}})", "f.json"); }),
            "f.json: field 'a.b[2]' = 1e400: must be a number within the range of a double (about 1.8e308)");
  // The same key in two objects is no repetition.
  EXPECT_NO_THROW(parse_json(R"({"a": {"x": 1}, "b": {"x": 1}, "x": 1})", "f.json"));
  EXPECT_EQ(error_of([] { parse_json(std::string(300, '[') + std::string(300, ']'), "f.json"); }),
            "f.json: invalid JSON: nested deeper than 256 levels");
  EXPECT_EQ(error_of([] { parse_json("{\"a\": }", "f.json").dump(); }).rfind("f.json: invalid JSON: ", 0), 0u);
}

TEST(JsonReader, TypedGettersGiveTheOneFormat) {
  const json j = json::parse(R"({"n": -1, "s": "x", "k": 2.5, "sub": {"v": [1, 2]}, "extra": true})");
  JsonReader r(j, "f.json");
  EXPECT_EQ(error_of([&] { r.number("n", positive("m", 1)); }), "f.json: field 'n' = -1: allowed (0, 1] m");
  EXPECT_EQ(error_of([&] { r.number("missing", between(0, 1)); }),
            "f.json: field 'missing' = (missing): required: a number in [0, 1]");
  EXPECT_EQ(error_of([&] { r.integer("k", 0, 5); }), "f.json: field 'k' = 2.5: must be an integer in [0, 5]");
  EXPECT_EQ(error_of([&] { r.choice("s", {"a", "b"}); }), "f.json: field 's' = \"x\": must be one of: a, b");
  JsonReader sub = r.object("sub");
  EXPECT_EQ(error_of([&] { sub.vector3("v"); }),
            "f.json: field 'sub.v' = [1,2]: must be an array of 3 numbers (finite)");
  EXPECT_EQ(error_of([&] { r.finish(); }),
            "f.json: field 'extra' = true: unknown key; allowed here: k, missing, n, s, sub");
}

TEST(JsonReader, DirectionsScaleBeforeTheNorm) {
  const json j = json::parse(
      R"({"big": [1e300, 1e300, 0], "tiny": [1e-200, 0, -1e-200], "zero": [0, 0, 0], "neg": [0, -5e307, 0]})");
  JsonReader r(j, "f.json");
  const Eigen::Vector3d big = r.direction("big"), tiny = r.direction("tiny"), neg = r.direction("neg");
  EXPECT_NEAR(big.x(), std::sqrt(0.5),
              2.3e-16);  // two ulps of 1/sqrt(2): one rounding in the scaled norm, one in the division
  EXPECT_NEAR(big.y(), std::sqrt(0.5), 2.3e-16);
  EXPECT_EQ(big.z(), 0.0);
  EXPECT_NEAR(tiny.x(), std::sqrt(0.5), 2.3e-16);
  EXPECT_NEAR(tiny.z(), -std::sqrt(0.5), 2.3e-16);
  EXPECT_EQ(neg, Eigen::Vector3d(0, -1, 0));
  EXPECT_EQ(error_of([&] { r.direction("zero"); }), "f.json: field 'zero' = [0,0,0]: must be a non-zero direction");
  // A unit vector must be one: an overflowing norm is no unit vector.
  EXPECT_EQ(error_of([&] { r.unit_vector("big"); }),
            "f.json: field 'big' = [1e+300,1e+300,0]: must be a unit vector (length 1 within 1e-3)");
}
