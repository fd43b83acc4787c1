// Furrow's entry point: everything else lives in app/cli (commands) and app/shell (the workbench).
#include "app/cli/cli.h"

int main(int argc, char** argv) { return furrow::app::run_cli(argc, argv); }
