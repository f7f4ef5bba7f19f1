#include <unistd.h>

#include <csignal>
#include <iostream>

#include "app.hpp"
#include "standard_output.hpp"

int main(int argc, char** argv) {
  // A write past the file-size limit (ulimit -f) then fails with EFBIG, which every writer
  // reports and cleans up after, instead of killing the process with SIGXFSZ mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  // Standard output through a buffer that keeps why a write failed, for run()'s final check;
  // stderr flushes it first, as std::cerr does std::cout, so that the two keep their order.
  smplsynth::cli::DescriptorBuffer standard_output(STDOUT_FILENO);
  std::ostream out(&standard_output);
  std::cerr.tie(&out);
  const int status =
      smplsynth::cli::run(std::vector<std::string>(argv + 1, argv + argc), out, std::cerr);
  std::cerr.tie(nullptr);  // `out` ends here; stderr may still be written at exit
  return status;
}
