#include "hdf5_format.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth::io::hdf5::format {
namespace {

// An address of all one bits: none (HADDR_UNDEF).
constexpr std::uint64_t kUndefined = std::numeric_limits<std::uint64_t>::max();
// An address no file reaches (one of 16 or 32 bytes whose high bytes are set).
constexpr std::uint64_t kBeyondAnyFile = kUndefined - 1;

// The unsigned little-endian integer in `bytes` (at most their first 8).
std::uint64_t little_endian(std::span<const std::byte> bytes) {
  std::uint64_t value = 0;
  for (std::size_t k = std::min<std::size_t>(bytes.size(), 8); k-- > 0;)
    value = (value << 8) | std::to_integer<std::uint64_t>(bytes[k]);
  return value;
}

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", value);
  return text;
}

// Reads the fields of one structure of the file in order. A field that would run past the end
// of the structure is an Error naming `where`, the structure (`what`) and the byte.
class Cursor {
 public:
  // `bytes`: the structure, starting at byte `offset` of the file.
  Cursor(std::span<const std::byte> bytes, std::uint64_t offset, std::string where,
         std::string what)
      : bytes_(bytes), offset_(offset), where_(std::move(where)), what_(std::move(what)) {}

  std::size_t left() const { return bytes_.size() - position_; }
  std::uint64_t offset() const { return offset_ + position_; }
  std::span<const std::byte> rest() const { return bytes_.subspan(position_); }

  std::span<const std::byte> take(std::uint64_t count) {
    if (count > left())
      refuse("runs past its end (" + std::to_string(count) + " bytes at byte " +
             std::to_string(offset()) + ", " + std::to_string(left()) + " left)");
    const std::span<const std::byte> taken = bytes_.subspan(position_, count);
    position_ += count;
    return taken;
  }
  void skip(std::uint64_t count) { (void)take(count); }
  std::uint64_t integer(std::size_t count) { return little_endian(take(count)); }
  // The next `count` bytes as a structure of their own (same names in errors).
  Cursor part(std::uint64_t count) {
    const std::uint64_t at = offset();
    return Cursor(take(count), at, where_, what_);
  }

  // An address of `count` bytes: kUndefined for all one bits.
  std::uint64_t address(std::size_t count) {
    const std::span<const std::byte> bytes = take(count);
    const auto ones = [](std::byte b) { return b == std::byte{0xff}; };
    const auto nonzero = [](std::byte b) { return b != std::byte{0}; };
    if (std::all_of(bytes.begin(), bytes.end(), ones)) return kUndefined;
    if (std::any_of(bytes.begin() + std::min<std::size_t>(count, 8), bytes.end(), nonzero))
      return kBeyondAnyFile;
    return little_endian(bytes);
  }

  // A name and its terminating NUL, which must come before the end.
  void name() {
    const std::span<const std::byte> bytes = rest();
    const auto nul = std::find(bytes.begin(), bytes.end(), std::byte{0});
    if (nul == bytes.end())
      refuse("has a name at byte " + std::to_string(offset()) + " without its terminating NUL");
    skip(static_cast<std::uint64_t>(nul - bytes.begin()) + 1);
  }

  // `count` items of `size` bytes each.
  void items(std::uint64_t count, std::uint64_t size) {
    if (size != 0 && count > left() / size)
      refuse("claims " + std::to_string(count) + " items of " + std::to_string(size) +
             " bytes at byte " + std::to_string(offset()) + ", past its end (" +
             std::to_string(left()) + " bytes left)");
    skip(count * size);
  }

  [[noreturn]] void refuse(const std::string& problem) const {
    fail(where_, "a damaged HDF5 file: " + what_ + " " + problem);
  }

 private:
  std::span<const std::byte> bytes_;
  std::uint64_t offset_;
  std::size_t position_ = 0;
  std::string where_;
  std::string what_;
};

// Bytes [address, address + size) of the file as a structure called `what`; Error when they
// are not all in the file.
Cursor file_range(std::span<const std::byte> file, std::uint64_t address, std::uint64_t size,
                  const std::string& where, const std::string& what) {
  if (address > file.size() || size > file.size() - address)
    fail(where, "a damaged HDF5 file: " + what + " at byte " + std::to_string(address) + " (" +
                    std::to_string(size) + " bytes) lies beyond its end (" +
                    std::to_string(file.size()) + " bytes)");
  return Cursor(file.subspan(address, size), address, where, what);
}

// Bytes from `address` to the end of the file, as a structure called `what`.
Cursor file_from(std::span<const std::byte> file, std::uint64_t address, const std::string& where,
                 const std::string& what) {
  return file_range(file, address, file.size() - std::min<std::uint64_t>(address, file.size()),
                    where, what);
}

// --- Object headers (format spec IV.A.1) ------------------------------------------------------

constexpr unsigned kLayoutMessage = 0x08;
constexpr unsigned kContinuationMessage = 0x10;
constexpr unsigned kVirtualLayout = 3;
// Far more continuation chunks than a writer makes (one per dozens of attributes): a bound on
// the walk of a header whose continuations were made to go on and on.
constexpr std::size_t kMostChunks = 4096;

struct Message {
  unsigned type = 0;
  Cursor data;
};

struct Chunk {
  std::uint64_t address = 0;
  std::uint64_t size = 0;
};

// The messages of one header chunk, appended to `messages`, and the chunks their continuation
// messages name, to `chunks`. Messages of version 1 headers start with 8 bytes; of version 2,
// with 4 (6 with creation order), and a chunk may end in a gap shorter than that.
void read_messages(Cursor chunk, int version, bool creation_order, const Sizes& sizes,
                   std::vector<Message>& messages, std::vector<Chunk>& chunks) {
  const std::size_t header = version == 1 ? 8 : creation_order ? 6 : 4;
  while (chunk.left() >= header) {
    const auto type = static_cast<unsigned>(chunk.integer(version == 1 ? 2 : 1));
    const std::uint64_t size = chunk.integer(2);
    chunk.skip(header - (version == 1 ? 4 : 3));  // flags, then reserved or creation order
    Message message{type, chunk.part(size)};
    if (type == kContinuationMessage) {
      Cursor fields = message.data;
      const std::uint64_t address = fields.address(sizes.addresses);
      chunks.push_back({address, fields.integer(sizes.lengths)});
    }
    messages.push_back(std::move(message));
  }
}

// Every message of the object header at `address`, its continuation chunks followed.
std::vector<Message> header_messages(std::span<const std::byte> file, const Sizes& sizes,
                                     std::uint64_t address, const std::string& where) {
  const std::string what = "the object header at byte " + std::to_string(address);
  Cursor header = file_from(file, address, where, what);
  std::vector<Message> messages;
  std::vector<Chunk> chunks;
  int version = 1;
  bool creation_order = false;
  if (header.left() >= 4 && std::memcmp(header.rest().data(), "OHDR", 4) == 0) {
    header.skip(4);
    version = static_cast<int>(header.integer(1));
    if (version != 2) header.refuse("has version " + std::to_string(version) + ": expected 2");
    const auto flags = static_cast<unsigned>(header.integer(1));
    creation_order = (flags & 0x04) != 0;
    if (flags & 0x20) header.skip(16);  // access, modification, change and birth times
    if (flags & 0x10) header.skip(4);   // attribute storage phase change values
    const std::uint64_t size = header.integer(std::size_t{1} << (flags & 0x03));
    read_messages(header.part(size), version, creation_order, sizes, messages, chunks);
  } else {
    version = static_cast<int>(header.integer(1));
    if (version != 1) header.refuse("has version " + std::to_string(version) + ": expected 1 or 2");
    header.skip(7);  // reserved, number of messages, reference count
    const std::uint64_t size = header.integer(4);
    header.skip(4);  // padding: messages are aligned on 8 bytes
    read_messages(header.part(size), version, creation_order, sizes, messages, chunks);
  }
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    if (k == kMostChunks)
      header.refuse("has more than " + std::to_string(kMostChunks) + " continuation chunks");
    Cursor chunk = file_range(file, chunks[k].address, chunks[k].size, where,
                              "a continuation chunk of " + what);
    if (version == 2) {  // "OCHK", the messages, a checksum
      if (chunk.left() < 8 || std::memcmp(chunk.take(4).data(), "OCHK", 4) != 0)
        chunk.refuse("has no signature");
      chunk = chunk.part(chunk.left() - 4);
    }
    read_messages(chunk, version, creation_order, sizes, messages, chunks);
  }
  return messages;
}

// --- Global heaps (format spec III.E) ----------------------------------------------------------

// Calls visit(index, data, at) for each object of the global heap collection `collection` (its
// bytes, header included, from file byte `at`), stepping as libhdf5 does: free space (index 0)
// counts its own header in its size; an object is its header and its data, padded to 8 bytes.
// A step that would not move the walk on (libhdf5 1.10 loops for ever on a free-space object of
// size 0: a hdf5_fuzz finding) or would leave the collection is an Error naming `where`.
template <class Visit>
void walk_heap(std::span<const std::byte> collection, std::uint64_t at, const Sizes& sizes,
               const std::string& where, Visit visit) {
  const std::size_t header = 8 + sizes.lengths;  // the collection's and each object's
  for (std::uint64_t object = header; object + header <= collection.size();) {
    const std::uint64_t index = little_endian(collection.subspan(object, 2));
    const std::uint64_t bytes = little_endian(collection.subspan(object + 8, sizes.lengths));
    const std::uint64_t step = index == 0 ? bytes : header + (bytes + 7) / 8 * 8;
    if (bytes > collection.size() || step == 0 || step > collection.size() - object)
      fail(where, "a damaged global heap (at byte " + std::to_string(at) + "): its object at byte " +
                      std::to_string(at + object) + " claims " + std::to_string(bytes) +
                      " bytes; expected a size that the collection holds");
    if (index != 0) visit(index, collection.subspan(object + header, bytes), at + object + header);
    object += step;
  }
}

// --- Virtual dataset mapping lists (format spec IV.A.2.i) -------------------------------------

// Object `index` of the global heap collection at `address`: the last of that index, as libhdf5
// reads a collection holding one twice.
Cursor heap_object(std::span<const std::byte> file, const Sizes& sizes, std::uint64_t address,
                   std::uint64_t index, const std::string& where) {
  const std::string what = "the global heap at byte " + std::to_string(address) +
                           " (holding a virtual dataset's mapping list)";
  Cursor prefix = file_range(file, address, 8 + sizes.lengths, where, what);
  if (std::memcmp(prefix.take(4).data(), "GCOL", 4) != 0 || prefix.integer(1) != 1)
    prefix.refuse("is not a global heap collection of version 1");
  prefix.skip(3);
  const Cursor collection = file_range(file, address, prefix.integer(sizes.lengths), where, what);
  std::optional<Cursor> found;
  walk_heap(collection.rest(), address, sizes, where,
            [&](std::uint64_t id, std::span<const std::byte> data, std::uint64_t at) {
              if (id == index)
                found.emplace(data, at, where,
                              "the mapping list of a virtual dataset (global heap object " +
                                  std::to_string(index) + " at byte " + std::to_string(at) + ")");
            });
  if (!found) prefix.refuse("has no object " + std::to_string(index));
  return *found;
}

constexpr std::uint64_t kMostRank = 32;  // H5S_MAX_RANK

std::uint64_t rank_of(Cursor& list) {
  const std::uint64_t rank = list.integer(4);
  if (rank == 0 || rank > kMostRank)
    list.refuse("holds a selection of rank " + std::to_string(rank) + ": expected 1 to " +
                std::to_string(kMostRank));
  return rank;
}

std::size_t width_of(Cursor& list) {
  const std::uint64_t width = list.integer(1);
  if (width != 2 && width != 4 && width != 8)
    list.refuse("holds a selection of " + std::to_string(width) +
                "-byte numbers: expected 2, 4 or 8");
  return static_cast<std::size_t>(width);
}

// One serialised dataspace selection (none, all, points or hyperslabs), of a version libhdf5
// writes, with everything it counts inside the list.
void selection(Cursor& list) {
  const std::uint64_t type = list.integer(4);
  const std::uint64_t version = list.integer(4);
  const auto unknown = [&] {
    list.refuse("holds a selection of type " + std::to_string(type) + " version " +
                std::to_string(version) +
                ": expected none or all (1), points (1, 2) or hyperslabs (1 to 3)");
  };
  constexpr std::uint64_t kRegular = 0x01;
  switch (type) {
    case 0:  // none
    case 3:  // all
      if (version != 1) unknown();
      list.skip(8);  // reserved, length
      return;
    case 1: {  // points: their coordinates
      if (version != 1 && version != 2) unknown();
      if (version == 1) list.skip(8);  // reserved, length
      const std::size_t width = version == 1 ? 4 : width_of(list);
      const std::uint64_t rank = rank_of(list);
      list.items(list.integer(width), rank * width);
      return;
    }
    case 2: {  // hyperslabs: blocks (start, end), or one regular (start, stride, count, block)
      if (version == 1) {
        list.skip(8);  // reserved, length
        const std::uint64_t rank = rank_of(list);
        list.items(list.integer(4), 2 * rank * 4);
        return;
      }
      if (version != 2 && version != 3) unknown();
      const std::uint64_t flags = list.integer(1);
      if (flags & ~kRegular)
        list.refuse("holds a hyperslab selection with unknown flags " + std::to_string(flags));
      const std::size_t width = version == 2 ? 8 : width_of(list);
      if (version == 2) list.skip(4);  // length
      const std::uint64_t rank = rank_of(list);
      if (flags & kRegular)
        list.items(rank, 4 * width);
      else if (version == 2)
        list.refuse("holds an irregular hyperslab selection of version 2");
      else
        list.items(list.integer(width), 2 * rank * width);
      return;
    }
    default:
      unknown();
  }
}

// A virtual dataset's mapping list: an encoding version (0), the number of entries, the entries
// (source file name, source dataset name, source selection, virtual selection) and the checksum
// of all before it. libhdf5 1.10 compares the checksum only after decoding every selection,
// trusting their ranks and counts: a rank of 62,979 overflowed a stack buffer in
// H5S_select_deserialize (a hdf5_fuzz finding).
void check_mapping_list(Cursor list, const Sizes& sizes) {
  if (list.left() < 4) list.refuse("is too short for its checksum");
  Cursor entries = list.part(list.left() - 4);
  const auto stored = static_cast<std::uint32_t>(list.integer(4));
  const std::uint32_t computed = lookup3(entries.rest());
  if (stored != computed)
    list.refuse("has the checksum " + hex(stored) + " but its bytes give " + hex(computed));
  if (const std::uint64_t version = entries.integer(1); version != 0)
    entries.refuse("has encoding version " + std::to_string(version) + ": expected 0");
  const std::uint64_t count = entries.integer(sizes.lengths);
  constexpr std::uint64_t kSmallestEntry = 2 + 2 * 16;  // two empty names, two of 'all'
  if (count > entries.left() / kSmallestEntry)
    entries.refuse("claims " + std::to_string(count) + " entries in " +
                   std::to_string(entries.left()) + " bytes");
  for (std::uint64_t k = 0; k < count; ++k) {
    entries.name();  // source file
    entries.name();  // source dataset
    selection(entries);
    selection(entries);
  }
  if (entries.left() != 0)
    entries.refuse("has " + std::to_string(entries.left()) + " bytes after its last entry");
}

}  // namespace

bool has_signature(std::span<const std::byte> head) {
  static constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  return head.size() >= sizeof kSignature &&
         std::memcmp(head.data(), kSignature, sizeof kSignature) == 0;
}

// HDF5 allows 2, 4, 8, 16 or 32 bytes for each size, but a 31-byte file with 2-byte addresses
// made H5Fopen (HDF5 1.10) take 3 GB and 10 s (a hdf5_fuzz finding); no writer uses them (h5py
// and HDF5 write 8), so addresses of 2 bytes are refused too.
Sizes check_superblock(std::span<const std::byte> head, const std::string& where) {
  const auto byte = [&](std::size_t k) { return std::to_integer<unsigned>(head[k]); };
  const unsigned version = byte(8);
  if (version > 3)
    fail(where, "HDF5 superblock version " + std::to_string(version) + ": expected 0 to 3");
  // Versions 0 and 1 hold three more version numbers and a reserved byte before the sizes.
  const std::size_t at = version <= 1 ? 13 : 9;
  const unsigned addresses = byte(at), lengths = byte(at + 1);
  if (addresses != 4 && addresses != 8 && addresses != 16 && addresses != 32)
    fail(where, "HDF5 superblock: addresses of " + std::to_string(addresses) +
                    " bytes: expected 4, 8, 16 or 32");
  if (lengths != 2 && lengths != 4 && lengths != 8 && lengths != 16 && lengths != 32)
    fail(where, "HDF5 superblock: lengths of " + std::to_string(lengths) +
                    " bytes: expected 2, 4, 8, 16 or 32");
  return {addresses, lengths};
}

void check_global_heaps(std::span<const std::byte> file, const std::string& where,
                        const Sizes& sizes) {
  static constexpr char kSignature[4] = {'G', 'C', 'O', 'L'};
  const std::size_t header = 8 + sizes.lengths;  // signature, version, reserved, size
  for (std::size_t at = 0; at + header <= file.size(); ++at) {
    const void* found = std::memchr(file.data() + at, kSignature[0], file.size() - at);
    if (found == nullptr) break;
    at = static_cast<std::size_t>(static_cast<const std::byte*>(found) - file.data());
    if (at + header > file.size()) break;
    if (std::memcmp(file.data() + at, kSignature, 4) != 0 ||
        little_endian(file.subspan(at + 4, 4)) != 1)
      continue;
    const std::uint64_t size = little_endian(file.subspan(at + 8, sizes.lengths));
    if (size < 4096 || size > file.size() - at) continue;  // not a collection
    walk_heap(file.subspan(at, size), at, sizes, where,
              [](std::uint64_t, std::span<const std::byte>, std::uint64_t) {});
  }
}

void check_virtual_layout(std::span<const std::byte> file, const Sizes& sizes, std::uint64_t header,
                          const std::string& where) {
  for (Message& message : header_messages(file, sizes, header, where)) {
    if (message.type != kLayoutMessage) continue;
    Cursor& layout = message.data;
    if (layout.integer(1) < 3) continue;  // versions 1 and 2 have no virtual class
    if (layout.integer(1) != kVirtualLayout) continue;
    const std::uint64_t heap = layout.address(sizes.addresses);
    const std::uint64_t index = layout.integer(4);
    if (heap != kUndefined) check_mapping_list(heap_object(file, sizes, heap, index, where), sizes);
  }
}

// hashlittle of lookup3.c (Bob Jenkins, 2006, public domain), byte by byte.
std::uint32_t lookup3(std::span<const std::byte> bytes, std::uint32_t seed) {
  const auto rotate = [](std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); };
  const auto byte = [&](std::size_t k, int shift) {
    return std::to_integer<std::uint32_t>(bytes[k]) << shift;
  };
  std::uint32_t a = 0xdeadbeef + static_cast<std::uint32_t>(bytes.size()) + seed;
  std::uint32_t b = a, c = a;
  std::size_t at = 0, left = bytes.size();
  // Adds `count` (1 to 4) bytes from `at` to `x`, the first the lowest.
  const auto add = [&](std::uint32_t& x, std::size_t from, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k)
      x += byte(from + k, static_cast<int>(8 * k));
  };
  while (left > 12) {
    add(a, at, 4);
    add(b, at + 4, 4);
    add(c, at + 8, 4);
    a -= c, a ^= rotate(c, 4), c += b;  // mix
    b -= a, b ^= rotate(a, 6), a += c;
    c -= b, c ^= rotate(b, 8), b += a;
    a -= c, a ^= rotate(c, 16), c += b;
    b -= a, b ^= rotate(a, 19), a += c;
    c -= b, c ^= rotate(b, 4), b += a;
    at += 12, left -= 12;
  }
  if (left == 0) return c;
  add(a, at, std::min<std::size_t>(left, 4));
  if (left > 4) add(b, at + 4, std::min<std::size_t>(left - 4, 4));
  if (left > 8) add(c, at + 8, left - 8);
  c ^= b, c -= rotate(b, 14);  // final
  a ^= c, a -= rotate(c, 11);
  b ^= a, b -= rotate(a, 25);
  c ^= b, c -= rotate(b, 16);
  a ^= c, a -= rotate(c, 4);
  b ^= a, b -= rotate(a, 14);
  c ^= b, c -= rotate(b, 24);
  return c;
}

}  // namespace smplsynth::io::hdf5::format
