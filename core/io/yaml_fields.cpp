// yaml-cpp parsing and field access with messages naming the file and the key.
#include "core/io/yaml_fields.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <new>
#include <system_error>

#include "core/util/error.h"

namespace furrow::io {

namespace {

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + n.Scalar().substr(0, 40) + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "?";
}

}  // namespace

YAML::Node parse_yaml_text(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.msg without yaml-cpp's "yaml-cpp: error at line ..." prefix; the mark is 0-based.
    throw Error("cannot parse '" + file + "' as YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const std::bad_alloc&) {
    throw Error("out of memory while reading '" + file + "' (" + std::to_string(text.size()) + " bytes)");
  }
}

std::string YamlField::where() const { return "'" + file_ + "': " + (path_.empty() ? std::string("the document") : path_); }

void YamlField::fail(const std::string& message) const { throw Error(where() + " " + message); }

std::optional<YamlField> YamlField::find(const std::string& key) const {
  if (!node_.IsMap()) fail("must be a map of keys, found " + kind_of(node_));
  const YAML::Node child = node_[key];
  if (!child.IsDefined()) return std::nullopt;
  return YamlField(child, file_, path_.empty() ? key : path_ + "." + key);
}

YamlField YamlField::operator[](const std::string& key) const {
  if (std::optional<YamlField> f = find(key)) return *f;
  throw Error("'" + file_ + "': " + (path_.empty() ? std::string() : path_ + " ") + "has no " + key);
}

std::vector<YamlField> YamlField::items(size_t max_items) const {
  if (!node_.IsSequence()) fail("must be a list, found " + kind_of(node_));
  if (node_.size() > max_items)
    fail("holds " + std::to_string(node_.size()) + " items, more than the " + std::to_string(max_items) + " expected");
  std::vector<YamlField> out;
  for (size_t i = 0; i < node_.size(); ++i) out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

std::string YamlField::str() const {
  if (!node_.IsScalar()) fail("must be a single value, found " + kind_of(node_));
  return node_.Scalar();
}

double YamlField::number() const {
  const std::string s = str();
  // from_chars over the whole scalar, independent of the locale: "12abc" and "" are refused; NaN
  // and infinities (".nan", "inf") are refused.
  const size_t skip = !s.empty() && s[0] == '+' ? 1 : 0;
  // YAML spells NaN and infinity .nan and .inf; from_chars knows only nan and inf.
  std::string lower;
  for (char c : s.substr(0, 8)) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".nan" || lower == ".inf" || lower == "-.inf" || lower == "+.inf") fail("is " + s + ": it must be a finite number");
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) fail("is " + s + ": it must be a finite number");
  if (s.size() == skip || ec != std::errc() || end != s.data() + s.size()) fail("must be a number, found " + kind_of(node_));
  if (!std::isfinite(v)) fail("is " + s + ": it must be a finite number");
  return v;
}

long long YamlField::integer(long long lo, long long hi) const {
  const std::string s = str();
  const size_t skip = !s.empty() && s[0] == '+' ? 1 : 0;
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) fail("is " + s + ", outside " + std::to_string(lo) + ".." + std::to_string(hi));
  if (s.size() == skip || ec != std::errc() || end != s.data() + s.size()) fail("must be an integer, found " + kind_of(node_));
  if (v < lo || v > hi) fail("is " + s + ", outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

std::vector<double> YamlField::numbers(size_t max_items) const {
  std::vector<double> out;
  for (const YamlField& f : items(max_items)) out.push_back(f.number());
  return out;
}

}  // namespace furrow::io
