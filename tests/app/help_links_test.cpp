// Warning help links (app/shell/help_links.h) cannot drift: every id has exactly one anchor in its
// guide page with a paragraph, every place the code emits a warning has an id, and every marker the
// registry matches on still occurs in the code. Reads the source tree, not the build.
#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/shell/headless.h"
#include "app/shell/help_links.h"
#include "app/shell/shell.h"

namespace fs = std::filesystem;
using namespace furrow::app;

namespace {

const fs::path kSource = fs::path(FURROW_ASSET_DIR).parent_path();

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SourceFile {
  fs::path path;
  std::string text;
};

// core/ and app/ sources, but not the registry itself (its markers would find themselves).
std::vector<SourceFile> sources() {
  std::vector<SourceFile> files;
  for (const char* dir : {"core", "app"})
    for (const auto& e : fs::recursive_directory_iterator(kSource / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".h")) continue;
      if (e.path().filename() == "help_links.cpp") continue;
      files.push_back({fs::relative(e.path(), kSource), slurp(e.path())});
    }
  return files;
}

// The string literals of `text` (no raw strings: the sites scanned do not use them).
std::vector<std::string> literals(const std::string& text) {
  std::vector<std::string> out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '"' || (i > 0 && text[i - 1] == '\'')) continue;
    std::string lit;
    size_t j = i + 1;
    for (; j < text.size() && text[j] != '"'; ++j) {
      if (text[j] == '\\' && j + 1 < text.size()) ++j;
      lit += text[j];
    }
    out.push_back(lit);
    i = j;
  }
  return out;
}

// The argument text of the call whose '(' is at `open`, up to its matching ')'.
std::string call_argument(const std::string& text, size_t open) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = open; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"' && text[i - 1] != '\'') in_string = true;
    else if (c == '(') ++depth;
    else if (c == ')' && --depth == 0) return text.substr(open + 1, i - open - 1);
  }
  return text.substr(open + 1);
}

struct Site {
  fs::path file;
  int line = 0;
  std::string argument;
};

// Every place a warning is emitted: `warnings.push_back(...)`, `w.push_back(...)` (mono's alias
// of result.warnings) and `log.warn(...)`.
std::vector<Site> warning_sites(const std::vector<SourceFile>& files) {
  std::vector<Site> sites;
  for (const SourceFile& f : files)
    for (const std::string call : {"warnings.push_back(", "w.push_back(", "log.warn("}) {
      for (size_t at = f.text.find(call); at != std::string::npos; at = f.text.find(call, at + 1)) {
        // A whole identifier: `w.push_back(` must not be the tail of `raw.push_back(`.
        if (call[0] == 'w' && call[1] == '.' && at > 0 && (std::isalnum(static_cast<unsigned char>(f.text[at - 1])) || f.text[at - 1] == '_'))
          continue;
        const int line = static_cast<int>(std::count(f.text.begin(), f.text.begin() + static_cast<long>(at), '\n')) + 1;
        sites.push_back({f.path, line, call_argument(f.text, at + call.size() - 1)});
      }
    }
  return sites;
}

// Sites whose message is made elsewhere, each with where its text is matched instead. A new
// entry needs the same: a reason why the message itself carries a marker.
struct Forwarded {
  const char* file;
  const char* argument;
  const char* why;
};
const Forwarded kForwarded[] = {
    {"core/calib/stereo.cpp", "\"left: \" + w", "a mono warning of the left camera: its own marker matches"},
    {"core/calib/stereo.cpp", "\"right: \" + w", "a mono warning of the right camera: its own marker matches"},
    {"core/calib/mono.cpp", "unobservable_warning(u.unobservable)", "uncertainty.cpp writes 'not observable from these views: '"},
    {"core/calib/stereo.cpp", "unobservable_warning(u.unobservable)", "uncertainty.cpp writes 'not observable from these views: '"},
    {"core/calib/mono.cpp", ".exclusion", "the view's exclusion: 'excluded by hand' or 'rejected: ', both markers"},
    {"core/calib/lidar_solver.cpp", "b", "the snprintf just above: 'the boards are nearly parallel'"},
    {"core/io/extrinsic_file.cpp", "x", "numbers read into a vector named w, not a warning"},
    {"app/shell/workbench.cpp", "settings_problem", "Settings::load writes '... could not be read (...); using defaults'"},
    {"app/panels/segmentation_panel.cpp", "e.what()", "a dataset's read error, naming the file: an error forwarded, explained by its own text"},
};

bool forwarded(const Site& s) {
  for (const Forwarded& f : kForwarded)
    if (s.file == f.file && s.argument.find(f.argument) != std::string::npos &&
        (std::string(f.argument).size() > 2 || s.argument == f.argument))
      return true;
  return false;
}

TEST(HelpLinks, EveryIdHasOneAnchorWithAParagraphInItsPage) {
  std::set<std::string_view> ids;
  for (const WarningTopic& t : warning_topics()) {
    EXPECT_TRUE(ids.insert(t.id).second) << "id " << t.id << " is registered twice";
    EXPECT_FALSE(t.markers.empty()) << t.id;
    const fs::path page = find_guide_file(t.page, {kSource / "docs"});
    ASSERT_FALSE(page.empty()) << t.id << ": no page docs/" << t.page;
    const std::string md = slurp(page);
    const std::string anchor = help_anchor(t.id);
    const size_t first = md.find(anchor);
    ASSERT_NE(first, std::string::npos) << "docs/" << t.page << " has no " << anchor << " for the warning " << t.id;
    EXPECT_EQ(md.find(anchor, first + 1), std::string::npos) << "docs/" << t.page << " has " << anchor << " twice";
    EXPECT_GT(help_paragraph_of(md, t.id).size(), 40u) << t.id << ": the paragraph at its anchor is too short to help";
  }
}

TEST(HelpLinks, EveryWarningAnchorInTheGuideIsARegisteredId) {
  // An anchor whose id is no longer registered is a paragraph nothing links to any more.
  std::set<std::string> ids;
  for (const WarningTopic& t : warning_topics()) ids.emplace(t.id);
  for (const auto& e : fs::recursive_directory_iterator(kSource / "docs")) {
    if (e.path().extension() != ".md") continue;
    const std::string md = slurp(e.path());
    for (size_t at = md.find("<a id=\""); at != std::string::npos; at = md.find("<a id=\"", at + 1)) {
      const size_t end = md.find('"', at + 7);
      const std::string id = md.substr(at + 7, end - at - 7);
      if (id.find('.') == std::string::npos) continue;  // not a warning id (those are area.what)
      EXPECT_TRUE(ids.count(id)) << e.path() << ": anchor " << id << " is not in app/shell/help_links.cpp";
    }
  }
}

TEST(HelpLinks, EveryWarningTheCodeEmitsHasAnId) {
  const std::vector<Site> sites = warning_sites(sources());
  ASSERT_GE(sites.size(), 25u) << "the scan found too few warning sites: did the code's idiom change?";
  for (const Site& s : sites) {
    if (forwarded(s)) continue;
    bool matched = false;
    for (const std::string& lit : literals(s.argument))
      for (const WarningTopic& t : warning_topics())
        for (std::string_view m : t.markers)
          matched = matched || lit.find(m) != std::string::npos;
    EXPECT_TRUE(matched) << s.file.string() << ":" << s.line << " emits a warning with no id: (" << s.argument
                         << "). Register it in app/shell/help_links.cpp and give it a paragraph in the guide";
  }
}

TEST(HelpLinks, EveryMarkerStillOccursInTheCode) {
  // A reworded warning would stop matching its marker, and so lose its link.
  std::vector<std::string> all;
  for (const SourceFile& f : sources())
    for (std::string& lit : literals(f.text)) all.push_back(std::move(lit));
  for (const WarningTopic& t : warning_topics())
    for (std::string_view m : t.markers) {
      const bool found = std::any_of(all.begin(), all.end(), [&](const std::string& lit) { return lit.find(m) != std::string::npos; });
      EXPECT_TRUE(found) << t.id << ": marker '" << m << "' is in no string literal of core/ or app/";
    }
}

TEST(HelpLinks, MessagesMatchTheirTopic) {
  // Messages as the solvers write them (numbers filled in), prefixes included.
  const std::pair<const char*, const char*> cases[] = {
      {"only 5 views used: 10-20 recommended", "calib.few-views"},
      {"left: only 5 views used: 10-20 recommended", "calib.few-views"},
      {"stereo uncertainty could not be computed: the residuals or their derivatives are not finite", "stereo.no-uncertainty"},
      {"uncertainty could not be computed: the residuals or their derivatives are not finite at the solution", "calib.no-uncertainty"},
      {"pair 'left03.jpg' not used: left view: rejected: 2.10 px > threshold 1.50 px", "stereo.pair-excluded"},
      {"view 'left03.jpg' rejected: 2.10 px > threshold 1.50 px", "calib.view-excluded"},
      {"fx is poorly determined (sigma above 0.5 %): add boards tilted 30-45 deg at several distances", "calib.focal-length"},
      {"k3 is not distinguishable from zero (sigma larger than the value): fix it", "calib.distortion-zero"},
      {"only 4 rings on the board (7 or more recommended): bring it closer", "lidar.few-rings"},
      {"3 poses have fewer than 7 rings on the board: expect a larger sigma", "lidar.few-rings"},
      {"corners cover only 31 % of the image: distortion is extrapolated near the edges", "calib.coverage"},
  };
  for (const auto& [message, id] : cases) {
    const WarningTopic* t = warning_topic(message);
    ASSERT_NE(t, nullptr) << message;
    EXPECT_EQ(t->id, id) << message;
  }
  EXPECT_EQ(warning_topic("calibrated: 13 of 13 views, RMS 0.336 px"), nullptr);
}

TEST(HelpLinks, ParagraphOfATableRowAndOfAParagraph) {
  const std::string md =
      "# Page\n\n| warning | what to do |\n|---|---|\n"
      "| <a id=\"x.row\"></a>`only N views` | capture **more**, see [the guide](../capture.md#mono) |\n"
      "| other | row |\n\n<a id=\"x.para\"></a>A paragraph\non two lines.\n\nNext paragraph.\n";
  EXPECT_EQ(help_paragraph_of(md, "x.row"), "only N views: capture more, see the guide");
  EXPECT_EQ(help_paragraph_of(md, "x.para"), "A paragraph on two lines.");
  EXPECT_EQ(help_paragraph_of(md, "x.none"), "");
}

TEST(HelpLinks, TheLogPanelsQuestionMarkOpensTheWarningsParagraph) {
  const fs::path dir = fs::temp_directory_path() / ("furrow-help-links-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  HeadlessWorkbench bench(800, 400, dir / "settings.json");
  Log& log = bench.shell().context().log;
  log.clear();
  log.warn("only 5 views used: 10-20 recommended");
  bench.render(3, "Log");
  // The first row of the message list starts at the list's cursor start; its "?" follows the time.
  ImGuiWindow* list = nullptr;
  for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows)
    if (std::string(w->Name).find("##log") != std::string::npos) list = w;
  ASSERT_NE(list, nullptr);
  const ImVec2 row = list->DC.CursorStartPos;
  ImGuiIO& io = bench.io();
  std::string opened;
  for (float x = row.x; x < row.x + 160 && opened.empty(); x += 3) {
    io.MousePos = ImVec2(x, row.y + 0.5f * ImGui::GetFontSize());
    bench.render(1, "Log");
    io.MouseDown[0] = true;
    bench.render(1, "Log");
    io.MouseDown[0] = false;
    bench.render(1, "Log");
    if (log.last().text.rfind("help: opening ", 0) == 0) opened = log.last().text;
  }
  ASSERT_FALSE(opened.empty()) << "no '?' to click on the warning's row";
  // The page of the id's registry entry, with the id as its fragment (headless: nothing launched).
  EXPECT_NE(opened.find((fs::path("panels") / "calibration.md").string() + "#calib.few-views"), std::string::npos) << opened;
  fs::remove_all(dir);
}

}  // namespace
