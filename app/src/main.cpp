#include "steadyhand/app/cli.hpp"

int main(int argc, char** argv) { return sh::run_cli(argc, argv); }
