// The shared helper for strict YAML files (scenarios, fault plans, sweep specs): failures read "FILE: FIELD: problem".
// Used by the scenario loader (scenario.cpp), the fault-plan loader (fault_plan.cpp) and `herd sweep` (herd/sweep.cpp).
#pragma once

#include "herd/fault_plan.hpp"
#include "herd/geometry.hpp"
#include "herd/grid_map.hpp"
#include "herd/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace herd::yaml_field {

// Values read from text are compared with this slack so that 0.1-grid numbers such as 14.9 + 0.1
// are not refused for floating-point noise, metres.
constexpr double kTol = 1e-9;

// x with `digits` significant digits.
inline std::string fmt(double x, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

// x with the stream's default 6 significant digits.
inline std::string fmt(double x) { return fmt(x, 6); }

inline std::string fmt(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The closest of `known` to `word` within edit distance 2, or "" when none is that close.
template <typename Range>
std::string closest(const std::string& word, const Range& known) {
  std::string best;
  std::size_t best_d = 3;  // suggest only within edit distance 2
  for (const auto& k : known) {
    const std::string candidate(k);
    const std::size_t d = edit_distance(word, candidate);
    if (d < best_d) {
      best_d = d;
      best = candidate;
    }
  }
  return best;
}

// ", did you mean 'X'?" when some known word is close, else " (WHAT: a, b, c)".
template <typename Range>
std::string suggestion(const std::string& word, const Range& known, const char* what) {
  const std::string best = closest(word, known);
  if (!best.empty()) return ", did you mean '" + best + "'?";
  std::string all;
  for (const auto& k : known) all += (all.empty() ? "" : ", ") + std::string(k);
  return std::string(" (") + what + ": " + all + ")";
}

// A YAML node with the dotted path that leads to it, so that every check is one call and every
// failure names the field it is about.
class Field {
 public:
  Field(YAML::Node node, std::string path, const std::string& file)
      : node_(std::move(node)), path_(std::move(path)), file_(&file) {}

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  bool is_map() const { return node_.IsMap(); }
  bool is_scalar() const { return node_.IsScalar(); }

  [[noreturn]] void fail(const std::string& problem) const { throw ScenarioError(*file_, path_, problem); }
  void check(bool ok, const std::string& problem) const {
    if (!ok) fail(problem);
  }

  // A map holding only `known` keys, each at most once.
  void check_keys(std::initializer_list<const char*> known) const {
    check_keys(std::vector<const char*>(known));
  }

  void check_keys(const std::vector<const char*>& known) const {
    check(node_.IsMap(), "expected a map, got " + describe());
    std::vector<std::string> seen;
    for (const auto& kv : node_) {
      check(kv.first.IsScalar(), "field names must be plain words, got " + Field(kv.first, path_, *file_).describe());
      const std::string key = kv.first.Scalar();
      const Field f = child(key);
      f.check(std::find(seen.begin(), seen.end(), key) == seen.end(), "duplicate field '" + key + "'");
      seen.push_back(key);
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; }))
        f.fail("unknown field '" + key + "'" + suggestion(key, known, "known fields"));
    }
  }

  std::optional<Field> optional(const char* key) const {
    const YAML::Node n = node_[key];
    if (!n.IsDefined()) return std::nullopt;
    return Field(n, child(key).path_, *file_);
  }

  Field require(const char* key) const {
    std::optional<Field> f = optional(key);
    if (!f) child(key).fail("missing required field");
    return *f;
  }

  // Like optional() and require(), but a key given with no value (`key:` or `key: ~`) counts as absent.
  std::optional<Field> optional_non_null(const char* key) const {
    std::optional<Field> f = optional(key);
    if (f && f->node_.IsNull()) return std::nullopt;
    return f;
  }

  Field require_non_null(const char* key) const {
    std::optional<Field> f = optional_non_null(key);
    if (!f) child(key).fail("missing required field");
    return *f;
  }

  std::vector<Field> items() const {
    check(node_.IsSequence(), "expected a list, got " + describe());
    std::vector<Field> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
      out.emplace_back(node_[i], path_ + "[" + std::to_string(i) + "]", *file_);
    return out;
  }

  // A non-empty list; a single scalar counts as a list of one (the scalar itself, same path).
  std::vector<Field> one_or_more() const {
    if (node_.IsScalar()) return {*this};
    std::vector<Field> out = items();
    check(!out.empty(), "expected at least one value, got an empty list");
    return out;
  }

  // A list of exactly n elements; `shape` shows the expected form, e.g. "[x, y]".
  std::vector<Field> items(std::size_t n, const char* shape) const {
    std::vector<Field> out = items();
    check(out.size() == n, std::string("expected ") + shape + ", got a list of " + std::to_string(out.size()) +
                               " element" + (out.size() == 1 ? "" : "s"));
    return out;
  }

  double number() const {
    check(unquoted_scalar(), "expected a number, got " + describe());
    double v = 0.0;
    check(YAML::convert<double>::decode(node_, v), "expected a number, got " + describe());
    check(std::isfinite(v), "expected a finite number, got " + describe());
    return v;
  }

  double positive() const {
    const double v = number();
    check(v > 0.0, "must be > 0, got " + fmt(v));
    return v;
  }

  double non_negative() const {
    const double v = number();
    check(v >= 0.0, "must be >= 0, got " + fmt(v));
    return v;
  }

  // A number in [0, 1].
  double probability() const {
    const double v = number();
    check(v >= 0.0 && v <= 1.0, "a probability must lie in [0, 1], got " + fmt(v));
    return v;
  }

  int integer() const {
    const double v = number();
    check(v == std::floor(v) && std::abs(v) <= std::numeric_limits<int>::max(), "expected an integer, got " + describe());
    return static_cast<int>(v);
  }

  // A whole number in [0, 2^64 - 1], written in decimal digits.
  std::uint64_t unsigned64() const {
    check(unquoted_scalar(), "expected a non-negative integer, got " + describe());
    const std::string& s = node_.Scalar();
    const bool digits = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
    check(digits, "expected a non-negative integer, got " + describe());
    std::uint64_t v = 0;
    for (char c : s) {
      const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
      check(v <= (std::numeric_limits<std::uint64_t>::max() - d) / 10, "must be < 2^64, got " + describe());
      v = v * 10 + d;
    }
    return v;
  }

  std::string text() const {
    check(node_.IsScalar(), "expected a string, got " + describe());
    return node_.Scalar();
  }

  Vec2 vec2() const {
    const std::vector<Field> xy = items(2, "[x, y]");
    return Vec2(xy[0].number(), xy[1].number());
  }

  // A point of the 0.1 m grid of MODEL.md section 4.
  Vec2 grid_vec2() const {
    const Vec2 p = vec2();
    check(on_grid(p.x()) && on_grid(p.y()), fmt(p) + " is not on the " + fmt(kCellSize) + " m grid");
    return p;
  }

  std::string describe() const {
    if (!node_.IsDefined() || node_.IsNull()) return "nothing";
    if (node_.IsMap()) return "a map";
    if (node_.IsSequence()) return "a list";
    return std::string(unquoted_scalar() ? "" : "the string ") + "'" + node_.Scalar() + "'";
  }

 private:
  Field child(const std::string& key) const { return Field(YAML::Node(), path_.empty() ? key : path_ + "." + key, *file_); }

  bool unquoted_scalar() const {
    const std::string tag = node_.Tag();
    return node_.IsScalar() && tag != "!" && tag != "tag:yaml.org,2002:str";
  }

  YAML::Node node_;
  std::string path_;
  const std::string* file_;
};

// The one YAML document of `yaml_text`; syntax errors and a second document throw ScenarioError
// with field "(yaml)". An empty text gives a null node.
inline YAML::Node load_document(const std::string& yaml_text, const std::string& source) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.is_null() ? std::string()
                                               : "line " + std::to_string(e.mark.line + 1) + ", column " +
                                                     std::to_string(e.mark.column + 1) + ": ";
    throw ScenarioError(source, "(yaml)", where + e.msg);
  }
  if (docs.size() > 1) throw ScenarioError(source, "(yaml)", "expected one YAML document, got " + std::to_string(docs.size()));
  return docs.empty() ? YAML::Node() : docs.front();
}

// The body of a `faults:` section (the map under the key), checked against `processes`.
// Defined in fault_plan.cpp; parse_fault_file and parse_scenario both call it.
FaultPlan read_faults(const Field& f, const std::vector<std::string>& processes);

}  // namespace herd::yaml_field
