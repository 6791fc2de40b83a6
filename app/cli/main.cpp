#include "steadyhand/cli/cli.hpp"

int main(int argc, char** argv) { return sh::run_cli(argc, argv); }
