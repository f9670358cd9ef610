// The `ballast` command line: run and check scenarios.
#include "cli_commands.hpp"

#include "decomposition/mpi_reducer.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  ballast::mpi::MpiSession mpi(argc, argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return ballast::cli::dispatch(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ballast: error: %s\n", e.what());
    return 1;
  }
}
