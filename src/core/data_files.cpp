#include "smplsynth/core/data_files.hpp"

#include <cstdlib>
#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth {

std::filesystem::path find_data_path(std::string_view relative, const char* env_var,
                                     std::string_view what, std::string_view hint) {
  if (const char* chosen = std::getenv(env_var); chosen && *chosen) return chosen;
  std::error_code ignored;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ignored);
  std::string looked;
  for (const std::filesystem::path& folder : {exe.parent_path(), exe.parent_path().parent_path()}) {
    const std::filesystem::path candidate = folder / relative;
    if (std::filesystem::exists(candidate, ignored)) return candidate;
    looked.append(looked.empty() ? "" : ", ").append(candidate.string());
  }
  std::string message = "not found (looked in ";
  message.append(env_var).append(", ").append(looked).append(")");
  if (!hint.empty()) message.append("; ").append(hint);
  fail(what, message);
}

}  // namespace smplsynth
