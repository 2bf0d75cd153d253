// jointctl: talks to jointd's control socket (src/ctl/jointctl.hpp).
#include <unistd.h>

#include <csignal>
#include <iostream>

#include "ctl/jointctl.hpp"

namespace {
std::atomic<bool> interrupted{false};
extern "C" void on_signal(int) { interrupted.store(true); }
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return jointd::ctl::run_jointctl(argc, argv, std::cout, std::cerr, ::isatty(STDOUT_FILENO) == 1, interrupted);
}
