// handsim: lists, describes, draws and runs the diagrams that ship with handsim.
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) { return handsim::cli::Main(argc, argv, std::cout, std::cerr); }
