#include "peglab/experiments/commands.hpp"

int main(int argc, char** argv) { return peglab::run_cli(argc, argv); }
