// libFuzzer target: an HDF5 file as each smplsynth reader of one meets it: a dataset shard
// (ShardReader: its faces, then the first rows of every dataset), dataset.h5 (ShardReader on each
// split group, whose virtual datasets may map only files beside it) and NPT weights
// (load_npt_weights, as `transfer --weights` and `check` read them).
//
// The readers take a path, so the bytes go to a file in a folder of this process's own (its pid
// in the name, removed at exit): a virtual dataset's relative sources are looked up there, where
// nothing else is. Contract under test (hdf5.hpp, shard_reader.hpp, weights_file.hpp): any input
// either reads or throws smplsynth::Error; nothing else may escape.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace {

namespace fs = std::filesystem;
using smplsynth::dataset::ShardReader;

const fs::path& fuzz_folder() {
  static const fs::path folder = [] {
    fs::path made = "/tmp/smplsynth-hdf5-fuzz-" + std::to_string(::getpid());
    fs::create_directories(made);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(fuzz_folder(), ignored);
    });
    return made;
  }();
  return folder;
}

// The first rows (at most two: a block of a real reader) of every dataset of every role.
void read_rows(const ShardReader& reader) {
  (void)reader.faces();
  for (const smplsynth::dataset::Role role : smplsynth::dataset::kRoles) {
    const auto group = reader.root().open_group(smplsynth::dataset::role_name(role));
    for (const std::string& name : group.children()) {
      const std::vector<std::int64_t> shape = group.open_dataset(name).shape();
      if (!shape.empty()) (void)reader.read(role, name, 0, std::min<std::int64_t>(shape[0], 2));
    }
  }
}

template <class Read>
void expect_only_errors(Read read) {
  try {
    read();
  } catch (const smplsynth::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path path = fuzz_folder() / "input.h5";
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  expect_only_errors([&] { read_rows(ShardReader(path)); });
  expect_only_errors([&] {
    for (const std::string& split : ShardReader(path).root().children())
      if (split != "faces") expect_only_errors([&] { read_rows(ShardReader(path, split)); });
  });
  expect_only_errors([&] { (void)smplsynth::transfer::load_npt_weights(path); });
  fs::remove(path);
  return 0;
}
