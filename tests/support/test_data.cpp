#include "support/test_data.hpp"

#include <fstream>
#include <random>
#include <sstream>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"

namespace smplsynth::testing {

std::filesystem::path data_path(std::string_view name) {
  return std::filesystem::path(SMPLSYNTH_TEST_DATA_DIR) / name;
}

ScratchDir::ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  for (char& c : name)
    if (c == '/') c = '_';
  path_ = std::filesystem::temp_directory_path() /
          ("smplsynth-" + name + "-" + std::to_string(std::random_device{}()));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::map<std::string, std::string> file_digests(const std::filesystem::path& dir) {
  std::map<std::string, std::string> digests;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.is_regular_file())
      digests[std::filesystem::relative(entry.path(), dir).string()] = sha256_file(entry.path());
  return digests;
}

::testing::AssertionResult throws_error_with(const std::function<void()>& action,
                                             std::initializer_list<std::string_view> fragments) {
  try {
    action();
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string_view fragment : fragments)
      if (message.find(fragment) == std::string::npos)
        return ::testing::AssertionFailure()
               << "message \"" << message << "\" lacks \"" << fragment << "\"";
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-Error exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace smplsynth::testing
