// The one place CLI subcommands are registered. Add a line per new command file.
#include "app/cli/command.h"

namespace furrow::app {

void add_gui_commands(CLI::App& root, CommandContext& context);         // open, demo
void add_screenshot_command(CLI::App& root, CommandContext& context);   // screenshot
void add_bench_command(CLI::App& root, CommandContext& context);        // bench
void add_calibrate_command(CLI::App& root, CommandContext& context);    // calibrate mono|stereo
void add_export_command(CLI::App& root, CommandContext& context);       // export
void add_synth_command(CLI::App& root, CommandContext& context);        // synth mono|stereo|lidar
void add_synth_farm_commands(CLI::App& root, CommandContext& context);  // synth aisle, synth rows
void add_segment_command(CLI::App& root, CommandContext& context);      // segment eval, segment tune
void add_navline_command(CLI::App& root, CommandContext& context);      // navline
void add_cloud_command(CLI::App& root, CommandContext& context);        // cloud info|convert|project|ground|clusters
void add_features_command(CLI::App& root, CommandContext& context);     // features
void add_match_command(CLI::App& root, CommandContext& context);        // match
void add_calibrate_lidar_command(CLI::App& root, CommandContext& context);  // calibrate lidar, synth lidarcal
void add_refine_command(CLI::App& root, CommandContext& context);       // refine lidar, synth lidarscene

void add_rows_command(CLI::App& root, CommandContext& context);         // rows

CLI::App& subcommand_group(CLI::App& root, const std::string& name, const std::string& description) {
  for (CLI::App* sub : root.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == name) return *sub;
  }
  CLI::App* sub = root.add_subcommand(name, description);
  sub->require_subcommand(1);
  return *sub;
}

void add_all_commands(CLI::App& root, CommandContext& context) {
  add_gui_commands(root, context);
  add_screenshot_command(root, context);
  add_bench_command(root, context);
  add_calibrate_command(root, context);
  add_export_command(root, context);
  add_synth_command(root, context);
  add_synth_farm_commands(root, context);
  add_segment_command(root, context);
  add_navline_command(root, context);
  add_cloud_command(root, context);
  add_features_command(root, context);
  add_match_command(root, context);
  add_calibrate_lidar_command(root, context);
  add_refine_command(root, context);

  add_rows_command(root, context);
}

}  // namespace furrow::app
