// Reading YAML calibration files (ROS camera_info, Kalibr camchain) as hostile input: parse errors
// and wrong types become furrow::Error naming the file and the key ("'cam.yaml': camera_matrix.data[4]
// must be a number") instead of yaml-cpp's "bad conversion".
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace furrow::io {

// Parses `text`; throws furrow::Error("cannot parse '<file>' as YAML: line L, column C: ...").
YAML::Node parse_yaml_text(const std::string& text, const std::string& file);

// One node inside a parsed document and where it sits.
class YamlField {
 public:
  YamlField(YAML::Node node, std::string file, std::string path = "")
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

  const YAML::Node& node() const { return node_; }
  std::string where() const;  // "'<file>': <path>"

  YamlField operator[](const std::string& key) const;           // throws unless a map holding key
  std::optional<YamlField> find(const std::string& key) const;  // throws unless a map; nullopt when absent
  std::vector<YamlField> items(size_t max_items) const;         // throws unless a sequence of at most max_items

  std::string str() const;                                      // a scalar
  double number() const;                                        // a finite number
  long long integer(long long lo, long long hi) const;          // an integer within [lo, hi]
  std::vector<double> numbers(size_t max_items) const;          // a sequence of finite numbers

  [[noreturn]] void fail(const std::string& message) const;     // throws furrow::Error("<where> <message>")

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace furrow::io
