// JSON parsing with a depth limit and field access with messages naming the file and the key.
#include "core/io/json_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

#include "core/util/error.h"

namespace furrow::io {

using nlohmann::json;

namespace {

// nlohmann messages start with "[json.exception.parse_error.101] parse error at "; keep the rest.
std::string plain(const std::string& what) {
  std::string s = what;
  if (const auto at = s.find("] "); !s.empty() && s[0] == '[' && at != std::string::npos) s.erase(0, at + 2);
  const std::string prefix = "parse error at ";
  if (s.compare(0, prefix.size(), prefix) == 0) s.erase(0, prefix.size());
  return s;
}

std::string type_of(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_null()) return "null";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "a binary value";
}

// The deepest nesting of arrays and objects, by one pass over the text (strings skipped). nlohmann's
// callback parser could enforce this too, but it is quadratic on long arrays.
int nesting_depth(std::string_view text, int stop_above) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > stop_above) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

json parse_json_text(std::string_view text, const std::string& file, int max_depth) {
  // Deep nesting is refused before parsing: printing, copying or destroying such a value recurses.
  if (nesting_depth(text, max_depth) > max_depth)
    throw Error(file + " nests arrays or objects deeper than " + std::to_string(max_depth) + " levels: not a file Furrow wrote");
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    throw Error(file + " is not valid JSON (" + plain(e.what()) + ")");
  } catch (const json::exception& e) {  // out_of_range.406: a number beyond double's range (1e999)
    throw Error(file + " is not valid JSON (" + plain(e.what()) + ")");
  } catch (const std::bad_alloc&) {
    throw Error("out of memory while reading " + file + " (" + std::to_string(text.size()) + " bytes)");
  }
}

std::string JsonField::where() const { return path_.empty() ? file_ : file_ + ": " + path_; }

void JsonField::fail(const std::string& message) const {
  throw Error(path_.empty() ? file_ + ": the document " + message : where() + " " + message);
}

void JsonField::expect(bool ok, const char* wanted) const {
  if (!ok) fail(std::string("must be ") + wanted + ", found " + type_of(*value_));
}

JsonField JsonField::operator[](const char* key) const {
  if (std::optional<JsonField> f = find(key)) return *f;
  throw Error(where() + " has no key \"" + key + "\"");
}

std::optional<JsonField> JsonField::find(const char* key) const {
  expect(value_->is_object(), "an object");
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonField(*it, file_, path_.empty() ? std::string(key) : path_ + "." + key);
}

bool JsonField::has(const char* key) const { return value_->is_object() && value_->contains(key); }

JsonField JsonField::at(size_t index) const {
  expect(value_->is_array(), "an array");
  if (index >= value_->size())
    fail("holds " + std::to_string(value_->size()) + " items, needs at least " + std::to_string(index + 1));
  return JsonField((*value_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

std::vector<JsonField> JsonField::items(size_t max_items) const {
  expect(value_->is_array(), "an array");
  if (value_->size() > max_items)
    fail("holds " + std::to_string(value_->size()) + " items, more than the " + std::to_string(max_items) + " Furrow accepts");
  std::vector<JsonField> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) out.emplace_back((*value_)[i], file_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

std::string JsonField::str() const {
  expect(value_->is_string(), "a string");
  return value_->get<std::string>();
}

bool JsonField::boolean() const {
  expect(value_->is_boolean(), "true or false");
  return value_->get<bool>();
}

double JsonField::number() const {
  expect(value_->is_number(), "a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("must be a finite number");
  return v;
}

double JsonField::number_or_nan() const {
  if (value_->is_null()) return std::numeric_limits<double>::quiet_NaN();
  expect(value_->is_number(), "a number or null");
  return value_->get<double>();
}

long long JsonField::integer(long long lo, long long hi) const {
  expect(value_->is_number_integer() || value_->is_number_unsigned(), "an integer");
  if (value_->is_number_unsigned() && value_->get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail("is " + std::to_string(value_->get<unsigned long long>()) + ", outside " + std::to_string(lo) + ".." + std::to_string(hi));
  const long long v = value_->get<long long>();
  if (v < lo || v > hi) fail("is " + std::to_string(v) + ", outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

std::vector<std::string> JsonField::strings(size_t max_items) const {
  std::vector<std::string> out;
  for (const JsonField& f : items(max_items)) out.push_back(f.str());
  return out;
}

}  // namespace furrow::io
