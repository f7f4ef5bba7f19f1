#include "support/weights_files.hpp"

#include <span>

#include "smplsynth/io/file.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "support/test_data.hpp"

namespace smplsynth::testing {

void write_raw_hdf5_weights(const std::filesystem::path& path, const io::StateDict& dict,
                            std::string_view format, std::int64_t format_version,
                            std::string_view architecture) {
  io::hdf5::File file = io::hdf5::File::create(path);
  {
    io::hdf5::Group root = file.root();
    root.set_attribute("format", format);
    root.set_attribute("format_version", format_version);
    root.set_attribute("architecture", architecture);
    io::hdf5::Group parameters = root.create_group("parameters");
    for (const io::NamedTensor& tensor : dict.tensors)
      parameters.create_dataset(tensor.key, tensor.array.dtype, tensor.array.shape)
          .write_rows(0, std::span<const std::byte>(tensor.array.data));
  }
  file.close();
}

void write_truncated_copy(const std::filesystem::path& from, const std::filesystem::path& to,
                          std::size_t keep) {
  const std::vector<std::byte> bytes = io::read_file_bytes(from);
  write_bytes(to, std::string_view(reinterpret_cast<const char*>(bytes.data()),
                                   std::min(keep, bytes.size())));
}

}  // namespace smplsynth::testing
