#include "peglab/experiments/catalog.hpp"
#include "peglab/experiments/commands.hpp"

// The stock `peglab`: the built-in catalog; plugins are loaded by run_cli.
int main(int argc, char** argv) {
  peglab::Catalog catalog = peglab::builtin_catalog();
  return peglab::run_cli(argc, argv, catalog);
}
