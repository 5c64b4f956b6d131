// The `icarus` command (app/cli.cpp).
#include "app/commands.hpp"

int main(int argc, char** argv) { return icarus::app::run_cli(argc, argv, false); }
