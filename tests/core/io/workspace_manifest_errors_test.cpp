// Malformed workspace manifests: every one is a furrow::Error naming workspace.json and the key,
// never nlohmann's exception text, and the file is left as it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/io/atomic_file.h"
#include "core/io/workspace.h"
#include "core/util/error.h"

namespace fs = std::filesystem;
using furrow::io::Workspace;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("furrow-wsbad-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kHead = R"({"format": "furrow-workspace", "format_version": 1, )";

// Loads `manifest` and expects a furrow::Error naming the manifest and holding `needle`.
void expect_refused(const std::string& name, const std::string& manifest, const std::string& needle) {
  const fs::path d = fresh_dir(name);
  furrow::io::write_file_atomic(d / "workspace.json", manifest);
  try {
    Workspace::load(d);
    ADD_FAILURE() << name << ": the manifest loaded; expected an error mentioning " << needle;
  } catch (const furrow::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((d / "workspace.json").string()), std::string::npos) << name << ": " << m;
    EXPECT_NE(m.find(needle), std::string::npos) << name << ": expected '" << needle << "' in: " << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << name << ": nlohmann's text leaked: " << m;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": not a furrow::Error: " << e.what();
  }
  EXPECT_EQ(furrow::io::read_file(d / "workspace.json"), manifest) << name << ": the file was changed";
}

TEST(WorkspaceManifestErrors, FormatOfTheWrongTypeNamesTheKey) {
  expect_refused("format-number", R"({"format": 1})", "\"format\": \"furrow-workspace\"");
}

// Found by fuzzing Workspace::decode: nlohmann reports a number overflow as out_of_range, not as
// parse_error, and it escaped as a raw nlohmann exception.
TEST(WorkspaceManifestErrors, NumberBeyondDoubleRangeIsInvalidJson) {
  expect_refused("overflow", R"({"format": "furrow-workspace", "format_version": 1, "datasets": 1e999, "results": []})",
                 "is not valid JSON (number overflow");
}

TEST(WorkspaceManifestErrors, NonObjectRootIsNotAManifest) {
  expect_refused("root-array", "[1, 2, 3]", "is not a Furrow workspace manifest");
  expect_refused("root-string", "\"furrow-workspace\"", "is not a Furrow workspace manifest");
}

TEST(WorkspaceManifestErrors, WrongTypesNameTheKeyPath) {
  expect_refused("version-string", R"({"format": "furrow-workspace", "format_version": "1", "datasets": [], "results": []})",
                 "format_version must be an integer, found a string");
  expect_refused("datasets-object", kHead + R"("datasets": {"a": 1}, "results": []})", "datasets must be an array, found an object");
  expect_refused("datasets-number", kHead + R"("datasets": 7, "results": []})", "datasets must be an array, found an integer");
  expect_refused("name-number", kHead + R"("datasets": [{"name": 5, "kind": "image_set"}], "results": []})",
                 "datasets[0].name must be a string, found an integer");
  expect_refused("file-number", kHead + R"("datasets": [{"name": "a", "kind": "image_set", "files": ["x.png", 3]}], "results": []})",
                 "datasets[0].files[1] must be a string");
  expect_refused("meta-array", kHead + R"("datasets": [{"name": "a", "kind": "image_set", "meta": []}], "results": []})",
                 "datasets[0].meta must be an object");
  expect_refused("title-null", kHead + R"("title": null, "datasets": [], "results": []})", "title must be a string, found null");
  expect_refused("kind-unknown", kHead + R"("datasets": [{"name": "a", "kind": "photos"}], "results": []})",
                 "datasets[0].kind is wrong: unknown dataset kind 'photos'");
  expect_refused("summary-string", kHead + R"("datasets": [], "results": [{"name": "r", "summary": "x"}]})",
                 "results[0].summary must be an object");
}

TEST(WorkspaceManifestErrors, MissingKeysAreNamed) {
  expect_refused("no-version", R"({"format": "furrow-workspace", "datasets": [], "results": []})", "has no format_version");
  expect_refused("no-datasets", kHead + R"("results": []})", "has no key \"datasets\"");
  expect_refused("no-name", kHead + R"("datasets": [{"kind": "image_set"}], "results": []})", "datasets[0] has no key \"name\"");
  expect_refused("no-result-name", kHead + R"("datasets": [], "results": [{"kind": "preset"}]})", "results[0] has no key \"name\"");
}

TEST(WorkspaceManifestErrors, ArraysBeyondTheLimitsAndDeepNestingAreRefused) {
  std::string many = kHead + "\"datasets\": [], \"results\": [";
  for (int i = 0; i <= 100000; ++i) many += i ? ",{}" : "{}";
  many += "]}";
  expect_refused("many-results", many, "results holds 100001 items, more than the 100000 Furrow accepts");
  const std::string deep = kHead + "\"datasets\": [{\"name\": \"a\", \"kind\": \"image_set\", \"meta\": {\"x\": " +
                           std::string(1000, '[') + std::string(1000, ']') + "}}], \"results\": []}";
  expect_refused("deep", deep, "deeper than 64 levels");
  expect_refused("version-huge", R"({"format": "furrow-workspace", "format_version": 99999999999, "datasets": [], "results": []})",
                 "format_version is 99999999999, outside 1..");
}

// Linux file names may be any bytes; JSON holds UTF-8 only. The save says so instead of leaking
// nlohmann's type_error, and the manifest on disk stays as it was.
TEST(WorkspaceManifestErrors, NonUtf8FileNameIsASaveErrorNamingTheManifest) {
  const fs::path d = fresh_dir("utf8");
  Workspace w = Workspace::create(d);
  w.save();
  const std::string before = furrow::io::read_file(d / "workspace.json");
  furrow::io::Dataset ds;
  ds.name = "captures";
  ds.files = {"img\xff\xfe.png"};
  w.add_dataset(ds);
  try {
    w.save();
    ADD_FAILURE() << "a manifest with a non-UTF-8 name was written";
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "workspace.json").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("UTF-8"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a furrow::Error: " << e.what();
  }
  EXPECT_EQ(furrow::io::read_file(d / "workspace.json"), before);
}

TEST(WorkspaceManifestErrors, DecodeReadsTheSameBytesAsLoad) {
  const std::string ok = kHead + R"("title": "t", "datasets": [{"name": "a", "kind": "image_set", "files": ["x.png"]}], "results": []})";
  const Workspace w = Workspace::decode(ok, "/tmp/somewhere");
  ASSERT_EQ(w.datasets.size(), 1u);
  EXPECT_EQ(w.datasets[0].files, std::vector<std::string>{"x.png"});
  EXPECT_EQ(w.title, "t");
  EXPECT_THROW(Workspace::decode("", "/tmp/somewhere"), furrow::Error);
  EXPECT_THROW(Workspace::decode(std::string("{\"format\"\0", 11), "/tmp/somewhere"), furrow::Error);
}

}  // namespace
