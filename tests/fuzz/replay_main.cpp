// A plain main for a libFuzzer target: runs LLVMFuzzerTestOneInput once on every file given (a
// folder stands for the files in it), as `TARGET -runs=0 -timeout=T CORPUS...` does.
//
// Linked into the sanitizer build (g++, ASan + UBSan), it replays the committed seed corpora in
// ctest without a separate clang build: the same inputs through the same code under the same
// sanitizers. libFuzzer's other limits come from elsewhere: -timeout from `--timeout SECONDS`
// here (SIGALRM ends the process, naming the input), -rss_limit_mb / -malloc_limit_mb from
// ASAN_OPTIONS (hard_rss_limit_mb, max_allocation_size_mb; tests/fuzz/CMakeLists.txt sets them).
//
//   TARGET_replay [--timeout SECONDS] PATH...
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The input being run, for the timeout message (a signal handler may only read it).
char current_input[4096] = "";

void on_timeout(int) {
  const char prefix[] = "fuzz replay: timeout on ";
  (void)!::write(STDERR_FILENO, prefix, sizeof prefix - 1);
  (void)!::write(STDERR_FILENO, current_input, std::char_traits<char>::length(current_input));
  (void)!::write(STDERR_FILENO, "\n", 1);
  std::_Exit(70);
}

// Every regular file under the given paths, folders in sorted order (a stable report).
std::vector<fs::path> input_files(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  for (const std::string& path : paths) {
    if (fs::is_directory(path)) {
      std::vector<fs::path> inside;
      for (const fs::directory_entry& entry : fs::recursive_directory_iterator(path))
        if (entry.is_regular_file()) inside.push_back(entry.path());
      std::sort(inside.begin(), inside.end());
      files.insert(files.end(), inside.begin(), inside.end());
    } else if (fs::is_regular_file(path)) {
      files.emplace_back(path);
    } else {
      std::fprintf(stderr, "fuzz replay: %s: no such file or folder\n", path.c_str());
      std::exit(2);
    }
  }
  return files;
}

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (!file.eof() && file.fail()) {
    std::fprintf(stderr, "fuzz replay: %s: cannot be read\n", path.c_str());
    std::exit(2);
  }
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned timeout_seconds = 25;
  std::vector<std::string> paths;
  for (int k = 1; k < argc; ++k) {
    const std::string argument = argv[k];
    if (argument == "--timeout" && k + 1 < argc) {
      timeout_seconds = static_cast<unsigned>(std::stoul(argv[++k]));
    } else {
      paths.push_back(argument);
    }
  }
  if (paths.empty()) {
    std::fprintf(stderr, "usage: %s [--timeout SECONDS] PATH...\n", argv[0]);
    return 2;
  }
  const std::vector<fs::path> files = input_files(paths);
  if (files.empty()) {
    std::fprintf(stderr, "fuzz replay: no inputs in the given paths\n");
    return 2;
  }
  std::signal(SIGALRM, on_timeout);
  for (const fs::path& file : files) {
    const std::vector<std::uint8_t> bytes = read_bytes(file);
    const std::string name = file.string();
    name.copy(current_input, sizeof current_input - 1);
    current_input[std::min(name.size(), sizeof current_input - 1)] = '\0';
    ::alarm(timeout_seconds);
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    ::alarm(0);
  }
  std::printf("fuzz replay: %zu inputs, no findings\n", files.size());
  return 0;
}
