// Which paragraph of the user guide explains a warning: the one registry of warning ids
// (`calib.few-views`, `lidar.few-rings`, ...), each with the guide page that has its anchor
// (`<a id="calib.few-views"></a>`) and the fixed pieces of text that identify its message. The
// core's warnings are plain strings (files and the CLI print them), so the link is made here, by
// text, and tests/app/help_links_test.cpp checks that every warning the code emits has an id, every
// id has its paragraph and every marker still occurs in the code, so the three cannot drift.
#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::app {

struct WarningTopic {
  std::string_view id;    // stable: "area.what", the anchor in the guide
  std::string_view page;  // the guide page with the anchor, relative to docs/ ("panels/calibration.md")
  std::vector<std::string_view> markers;  // a message containing any of these is this warning
};

// Every warning topic, in matching order (the first topic with a marker in a message wins).
std::span<const WarningTopic> warning_topics();

// The topic of a warning message (prefixes such as "left: " do not matter); nullptr when none.
const WarningTopic* warning_topic(std::string_view message);

// The explicit anchor the guide carries for an id: <a id="ID"></a>.
std::string help_anchor(std::string_view id);

// The guide's root folders, in the order help_page_dirs() searches them (docs/, not docs/panels/).
std::vector<std::filesystem::path> guide_dirs();

// The first <dir>/<page> that exists; empty when none does.
std::filesystem::path find_guide_file(std::string_view page, const std::vector<std::filesystem::path>& dirs);

// The guide's paragraph for an id, as plain text: the table row or the paragraph that holds its
// anchor, without markdown markup (a table row reads "cell 1: cell 2"). Empty when the file cannot
// be read or has no such anchor.
std::string help_paragraph(const std::filesystem::path& guide_file, std::string_view id);

// The same from markdown text already read.
std::string help_paragraph_of(std::string_view markdown, std::string_view id);

}  // namespace furrow::app
