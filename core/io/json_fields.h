// Reading JSON documents from files as hostile input: parsing with a nesting limit, and typed access
// that names the file and the key path ("workspace.json: datasets[2].name must be a string, found a
// number") instead of leaking nlohmann's exception text.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace furrow::io {

// Parses `text`; throws furrow::Error("<file> is not valid JSON (line L, column C: ...)") on a
// syntax error, on nesting deeper than `max_depth` and when memory runs out.
nlohmann::json parse_json_text(std::string_view text, const std::string& file, int max_depth = 64);

// One value inside a parsed document and where it sits. Does not own the document.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string file, std::string path = "")
      : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  std::string where() const;  // "<file>: <path>" or "<file>" at the root

  JsonField operator[](const char* key) const;               // throws unless an object holding `key`
  std::optional<JsonField> find(const char* key) const;      // throws unless an object; nullopt when absent
  bool has(const char* key) const;                           // an object holding `key`
  JsonField at(size_t index) const;                          // throws unless an array longer than index
  std::vector<JsonField> items(size_t max_items) const;      // throws unless an array of at most max_items

  std::string str() const;                                   // throws unless a string
  bool boolean() const;
  double number() const;                                     // any finite JSON number
  double number_or_nan() const;                              // a number, or NaN for null (JSON has no NaN)
  long long integer(long long lo, long long hi) const;       // an integral number within [lo, hi]
  std::vector<std::string> strings(size_t max_items) const;  // an array of strings

  // Throws furrow::Error("<where> <message>").
  [[noreturn]] void fail(const std::string& message) const;

 private:
  void expect(bool ok, const char* wanted) const;
  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace furrow::io
