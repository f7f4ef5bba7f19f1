#include "smplsynth/io/torch_checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"
#include "zip_archive.hpp"

namespace smplsynth::io {
namespace {

constexpr std::string_view kOrderedDict = "collections.OrderedDict";
constexpr std::string_view kRebuildTensorV2 = "torch._utils._rebuild_tensor_v2";
constexpr std::string_view kRebuildTensor = "torch._utils._rebuild_tensor";
constexpr std::string_view kRebuildParameter = "torch._utils._rebuild_parameter";

// torch.serialization's MAGIC_NUMBER, as the 10 little-endian bytes of pickle's LONG1, and
// PROTOCOL_VERSION.
constexpr std::array<std::uint8_t, 10> kMagicBytes = {0x6c, 0xfc, 0x9c, 0x46, 0xf9,
                                                      0x20, 0x6a, 0xa8, 0x50, 0x19};
constexpr std::int64_t kProtocolVersion = 1001;

// The typed storage classes a persistent id names, and what their bytes hold.
struct StorageType {
  std::string_view name;
  std::optional<DType> dtype;  // nullopt: a type smplsynth does not read
  std::size_t element_size;
  std::string_view torch_dtype;
};
constexpr StorageType kStorageTypes[] = {
    {"torch.FloatStorage", DType::kFloat32, 4, "float32"},
    {"torch.DoubleStorage", DType::kFloat64, 8, "float64"},
    {"torch.HalfStorage", std::nullopt, 2, "float16"},
    {"torch.BFloat16Storage", std::nullopt, 2, "bfloat16"},
    {"torch.LongStorage", DType::kInt64, 8, "int64"},
    {"torch.IntStorage", DType::kInt32, 4, "int32"},
    {"torch.ShortStorage", std::nullopt, 2, "int16"},
    {"torch.CharStorage", std::nullopt, 1, "int8"},
    {"torch.ByteStorage", DType::kUInt8, 1, "uint8"},
    {"torch.BoolStorage", DType::kBool, 1, "bool"},
};

// What a tensor in the pickle says about its data; the bytes come from the container.
struct TensorRecord {
  std::string key;
  std::string storage_key;
  const StorageType* type = nullptr;
  std::int64_t storage_numel = 0;  // elements of the root storage, as the persistent id says
  std::int64_t view_offset = 0;    // elements: where a legacy storage view starts in its root
  std::int64_t view_numel = 0;     // elements the tensor may address (the view, or the root)
  std::int64_t offset = 0;         // elements, from the view's start
  std::vector<std::int64_t> shape;
  std::vector<std::int64_t> stride;  // elements
};

std::string expect_string(const PickleGraph& graph, PickleRef ref, std::string_view where,
                          std::string_view what) {
  const auto text = graph.string_value(ref);
  if (!text) fail(where, std::string(what) + ": expected a string, got " + graph.describe(ref));
  return std::string(*text);
}

std::vector<std::int64_t> expect_extents(const PickleGraph& graph, PickleRef ref,
                                         std::string_view where, std::string_view what) {
  const PickleObject& tuple = expect_pickle_kind(graph, ref, PickleKind::kTuple, where, what);
  std::vector<std::int64_t> extents;
  for (const PickleRef item : tuple.items) {
    const std::int64_t value = expect_pickle_int(graph, item, where, what);
    if (value < 0) fail(where, std::string(what) + ": negative entry " + std::to_string(value));
    extents.push_back(value);
  }
  return extents;
}

// ('storage', torch.FloatStorage, key, location, numel[, view_metadata]): the legacy format has
// the sixth item (None, or (view_key, offset, numel) for a view into the root storage).
void decode_storage_id(const PickleGraph& graph, PickleRef pid, std::string_view where,
                       TensorRecord& record) {
  const PickleObject& id =
      expect_pickle_kind(graph, graph.at(pid).items.at(0), PickleKind::kTuple, where, "storage id");
  if (id.items.size() != 5 && id.items.size() != 6)
    fail(where, "storage id: expected ('storage', type, key, location, numel[, view]), got " +
                    std::to_string(id.items.size()) + " items");
  if (expect_string(graph, id.items[0], where, "storage id") != "storage")
    fail(where, "storage id: expected 'storage' as its first item");
  const PickleObject& type = graph.at(id.items[1]);
  if (type.kind != PickleKind::kGlobal)
    fail(where, "storage id: expected a storage class, got " + graph.describe(id.items[1]));
  for (const StorageType& known : kStorageTypes)
    if (type.text == known.name) record.type = &known;
  if (record.type == nullptr) fail(where, "storage id: '" + type.text + "' is not a storage class");
  record.storage_key = expect_string(graph, id.items[2], where, "storage key");
  expect_string(graph, id.items[3], where, "storage location");  // "cpu", "cuda:0": read anyway
  record.storage_numel = expect_pickle_int(graph, id.items[4], where, "storage size");
  if (record.storage_numel < 0 || static_cast<std::uint64_t>(record.storage_numel) > kMaxElements)
    fail(where, "storage size " + std::to_string(record.storage_numel) + " is out of range");
  record.view_numel = record.storage_numel;
  if (id.items.size() == 6 && graph.at(id.items[5]).kind != PickleKind::kNone) {
    const PickleObject& view =
        expect_pickle_kind(graph, id.items[5], PickleKind::kTuple, where, "storage view");
    if (view.items.size() != 3) fail(where, "storage view: expected (key, offset, numel)");
    record.view_offset = expect_pickle_int(graph, view.items[1], where, "storage view offset");
    record.view_numel = expect_pickle_int(graph, view.items[2], where, "storage view size");
    if (record.view_offset < 0 || record.view_numel < 0 ||
        record.view_offset > record.storage_numel - record.view_numel)
      fail(where, "storage view [" + std::to_string(record.view_offset) + ", +" +
                      std::to_string(record.view_numel) + ") lies outside its storage of " +
                      std::to_string(record.storage_numel) + " elements");
  }
}

// _rebuild_tensor_v2(storage, storage_offset, size, stride, requires_grad, backward_hooks[, meta])
// or _rebuild_tensor(storage, storage_offset, size, stride); _rebuild_parameter(tensor, ...) wraps
// one of them.
TensorRecord decode_tensor(const PickleGraph& graph, PickleRef ref, const std::string& key,
                           std::string_view file) {
  const std::string where = join_context(file, key);
  std::string_view name = graph.class_name(ref);
  if (name == kRebuildParameter) {
    const PickleObject& args =
        expect_pickle_kind(graph, graph.at(ref).arguments, PickleKind::kTuple, where, "parameter");
    if (args.items.empty()) fail(where, "parameter: expected (tensor, requires_grad, hooks)");
    ref = args.items[0];
    name = graph.class_name(ref);
  }
  if (name != kRebuildTensorV2 && name != kRebuildTensor)
    fail(where, "expected a tensor, got " + graph.describe(ref));
  const PickleObject& args = expect_pickle_kind(graph, graph.at(ref).arguments, PickleKind::kTuple,
                                                where, "tensor arguments");
  if (args.items.size() < 4) fail(where, "tensor: expected (storage, offset, size, stride, ...)");
  TensorRecord record;
  record.key = key;
  expect_pickle_kind(graph, args.items[0], PickleKind::kPersistentId, where, "tensor storage");
  decode_storage_id(graph, args.items[0], where, record);
  record.offset = expect_pickle_int(graph, args.items[1], where, "storage offset");
  if (record.offset < 0) fail(where, "negative storage offset");
  record.shape = expect_extents(graph, args.items[2], where, "tensor size");
  record.stride = expect_extents(graph, args.items[3], where, "tensor stride");
  if (record.shape.size() != record.stride.size())
    fail(where, "tensor size has " + std::to_string(record.shape.size()) + " dimensions, stride " +
                    std::to_string(record.stride.size()));
  if (!byte_count(DType::kFloat64, record.shape))
    fail(where, "tensor too large: size " + shape_string(record.shape));
  if (!record.type->dtype)
    fail(where, "dtype " + std::string(record.type->torch_dtype) + " (" +
                    std::string(record.type->name) +
                    ") is not supported; expected float32, float64, int32, int64, uint8 or bool");
  return record;
}

// The root must be a dict (or OrderedDict) of tensors: what model.state_dict() gives.
std::vector<TensorRecord> decode_state_dict(const PickleGraph& graph, std::string_view where) {
  const PickleRef root = graph.root();
  const PickleObject& object = graph.at(root);
  const bool dict = object.kind == PickleKind::kDict ||
                    (object.kind == PickleKind::kObject && graph.class_name(root) == kOrderedDict);
  if (!dict)
    fail(where, "expected a state_dict (a dict of tensors), got " + graph.describe(root) +
                    "; save model.state_dict(), not the model");
  std::vector<TensorRecord> records;
  std::set<std::string> seen;
  for (std::size_t i = 0; i + 1 < object.items.size(); i += 2) {
    const std::string key = expect_string(graph, object.items[i], where, "state_dict key");
    if (!seen.insert(key).second) fail(join_context(where, key), "duplicate key");
    records.push_back(decode_tensor(graph, object.items[i + 1], key, where));
  }
  return records;
}

// Copies the tensor's elements, in C order, out of its storage's bytes (`storage` holds the root
// storage: storage_numel elements).
NamedTensor materialize(const TensorRecord& record, std::span<const std::byte> storage,
                        std::string_view file) {
  const std::string where = join_context(file, record.key);
  const std::size_t item = record.type->element_size;
  SMPLSYNTH_CHECK(storage.size() == static_cast<std::size_t>(record.storage_numel) * item);
  NdArray array{.dtype = *record.type->dtype, .shape = record.shape};
  const std::int64_t count = array.element_count();
  if (count == 0) return {record.key, std::move(array)};
  // Parameters never repeat storage elements; bounding the count by the storage also bounds the
  // memory a few bytes of pickle can ask for.
  if (count > record.view_numel)
    fail(where, "size " + shape_string(record.shape) + " has more elements than its storage (" +
                    std::to_string(record.view_numel) + ")");

  // 1. The highest element the tensor addresses must lie inside the view: walk the dimensions,
  //    spending what is left of the view (no products that could overflow). Extents of 1 take
  //    no steps, whatever their stride says.
  std::vector<std::int64_t> stride = record.stride;
  for (std::size_t d = 0; d < stride.size(); ++d)
    if (record.shape[d] == 1) stride[d] = 0;
  std::int64_t left = record.view_numel - 1 - record.offset;
  if (left < 0)
    fail(where, "storage offset " + std::to_string(record.offset) +
                    " lies outside its storage of " + std::to_string(record.view_numel) +
                    " elements");
  for (std::size_t d = 0; d < stride.size(); ++d) {
    const std::int64_t reach = record.shape[d] - 1;
    if (stride[d] != 0 && reach > left / stride[d])
      fail(where, "size " + shape_string(record.shape) + " with stride " +
                      shape_string(record.stride) + " and offset " + std::to_string(record.offset) +
                      " reaches past its storage of " + std::to_string(record.view_numel) +
                      " elements");
    left -= reach * stride[d];
  }

  // 2. Copy: one block when the strides are C-contiguous, else element by element.
  array.data.resize(static_cast<std::size_t>(count) * item);
  const std::byte* base = storage.data() + (record.view_offset + record.offset) * item;
  bool contiguous = true;
  std::int64_t expected = 1;
  for (std::size_t d = stride.size(); d-- > 0;) {
    if (record.shape[d] != 1 && stride[d] != expected) contiguous = false;
    expected *= record.shape[d];
  }
  if (contiguous) {
    std::memcpy(array.data.data(), base, array.data.size());
    return {record.key, std::move(array)};
  }
  std::vector<std::int64_t> index(stride.size(), 0);
  std::int64_t source = 0;  // elements from base
  for (std::int64_t n = 0; n < count; ++n) {
    std::memcpy(array.data.data() + n * item, base + source * item, item);
    for (std::size_t d = stride.size(); d-- > 0;) {
      source += stride[d];
      if (++index[d] < record.shape[d]) break;
      source -= stride[d] * record.shape[d];
      index[d] = 0;
    }
  }
  return {record.key, std::move(array)};
}

// Every tensor naming one storage must agree on its type and size.
void check_storage_agreement(const std::vector<TensorRecord>& records, std::string_view where) {
  std::map<std::string, const TensorRecord*> first;
  for (const TensorRecord& record : records) {
    const auto [it, inserted] = first.emplace(record.storage_key, &record);
    if (inserted) continue;
    if (it->second->type != record.type || it->second->storage_numel != record.storage_numel)
      fail(join_context(where, record.key), "storage '" + record.storage_key +
                                                "' is also used by '" + it->second->key +
                                                "' with another type or size");
  }
}

std::uint64_t storage_bytes(const TensorRecord& record) {
  return static_cast<std::uint64_t>(record.storage_numel) * record.type->element_size;
}

// -- legacy ------------------------------------------------------------------------------------

// Reads the hand-checked magic-number pickle (its 80-bit integer is wider than the unpickler's
// ints): PROTO n, an optional FRAME, LONG1 of 10 bytes, STOP. Returns its length.
std::size_t read_magic_number(std::span<const std::byte> bytes, std::string_view where) {
  const auto at = [&](std::size_t i) {
    return i < bytes.size() ? static_cast<std::uint8_t>(bytes[i]) : std::uint16_t{0x100};
  };
  std::size_t pos = 2;
  if (at(0) != 0x80 || at(1) < 2 || at(1) > 5) fail(where, "no PyTorch magic number");
  if (at(pos) == 0x95) pos += 9;  // FRAME and its 8-byte length
  if (at(pos) != 0x8a || at(pos + 1) != static_cast<int>(kMagicBytes.size()))
    fail(where, "no PyTorch magic number");
  pos += 2;
  for (const std::uint8_t expected : kMagicBytes)
    if (at(pos++) != expected) fail(where, "wrong PyTorch magic number (corrupt file?)");
  if (at(pos++) != '.') fail(where, "no PyTorch magic number");
  return pos;
}

class LegacyReader {
 public:
  LegacyReader(std::span<const std::byte> bytes, std::string_view where)
      : bytes_(bytes), where_(where) {}

  StateDict read() {
    pos_ = read_magic_number(bytes_, where_);
    const PickleGraph version = next_pickle(UnpicklePolicy{});
    if (version.at(version.root()).kind != PickleKind::kInt ||
        version.at(version.root()).integer != kProtocolVersion)
      fail(where_, "unsupported legacy protocol version (expected 1001)");
    const PickleGraph system = next_pickle(UnpicklePolicy{});
    if (const auto little = system.find(system.root(), "little_endian"))
      if (system.at(*little).kind != PickleKind::kBool || !system.at(*little).boolean)
        fail(where_, "written on a big-endian machine; only little-endian checkpoints are read");

    const PickleGraph state = next_pickle(torch_pickle_policy());
    const std::vector<TensorRecord> records = decode_state_dict(state, where_);
    check_storage_agreement(records, where_);

    // The storage keys, then each storage: int64 element count, raw bytes.
    const PickleGraph key_list = next_pickle(UnpicklePolicy{});
    const PickleObject& keys = expect_pickle_kind(key_list, key_list.root(), PickleKind::kList,
                                                  where_, "storage key list");
    std::map<std::string, std::span<const std::byte>> storages;
    for (const PickleRef ref : keys.items) {
      const std::string key = expect_string(key_list, ref, where_, "storage key list");
      const auto user = std::find_if(records.begin(), records.end(),
                                     [&](const TensorRecord& r) { return r.storage_key == key; });
      if (user == records.end())
        fail(where_, "storage '" + key + "' is listed but no tensor uses it");
      const std::string storage_where = where_ + ": storage '" + key + "'";
      const std::uint64_t count = read_u64(storage_where);
      if (count != static_cast<std::uint64_t>(user->storage_numel))
        fail(storage_where, "holds " + std::to_string(count) + " elements, the tensors declare " +
                                std::to_string(user->storage_numel));
      const std::uint64_t size = storage_bytes(*user);
      if (size > bytes_.size() - pos_)
        fail(storage_where, "truncated file (needs " + std::to_string(size) + " bytes, " +
                                std::to_string(bytes_.size() - pos_) + " left)");
      if (!storages.emplace(key, bytes_.subspan(pos_, size)).second)
        fail(storage_where, "listed twice");
      pos_ += size;
    }
    if (pos_ != bytes_.size())
      fail(where_, std::to_string(bytes_.size() - pos_) + " unexpected bytes after the storages");

    StateDict dict;
    for (const TensorRecord& record : records) {
      const auto found = storages.find(record.storage_key);
      if (found == storages.end())
        fail(join_context(where_, record.key),
             "its storage '" + record.storage_key + "' is not in the file");
      dict.tensors.push_back(materialize(record, found->second, where_));
    }
    return dict;
  }

 private:
  PickleGraph next_pickle(const UnpicklePolicy& policy) {
    std::size_t consumed = 0;
    const std::string where = where_ + ": pickle at byte " + std::to_string(pos_);
    PickleGraph graph = unpickle_prefix(bytes_.subspan(pos_), policy, where, consumed);
    pos_ += consumed;
    return graph;
  }
  std::uint64_t read_u64(std::string_view where) {
    if (bytes_.size() - pos_ < 8) fail(where, "truncated file (no element count)");
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i)
      value |= std::uint64_t(bytes_[pos_ + i]) << (8 * i);
    pos_ += 8;
    return value;
  }

  std::span<const std::byte> bytes_;
  std::string where_;
  std::size_t pos_ = 0;
};

// -- zip -----------------------------------------------------------------------------------------

StateDict read_zip(detail::ZipReader zip) {
  const std::string& where = zip.where();
  // 1. The one `data.pkl`, at the top or one folder down (`archive/data.pkl`).
  std::map<std::string, std::size_t> members;
  std::optional<std::string> prefix;
  bool torchscript = false;
  for (std::size_t i = 0; i < zip.size(); ++i) {
    const std::string name = zip.name(i);
    members.emplace(name, i);
    const std::size_t slash = name.find('/');
    const std::string tail = slash == std::string::npos ? name : name.substr(slash + 1);
    if (tail == "constants.pkl" || tail.starts_with("code/")) torchscript = true;
    if (tail != "data.pkl") continue;
    if (prefix) fail(where, "more than one data.pkl member");
    prefix = name.substr(0, name.size() - tail.size());
  }
  if (torchscript)
    fail(where, "a TorchScript archive (torch.jit.save); expected torch.save(model.state_dict())");
  if (!prefix) fail(where, "no data.pkl member: not a PyTorch checkpoint");

  // 2. The state_dict pickle, then each storage it names, from `data/<key>`.
  const std::vector<std::byte> pickle = zip.read(members.at(*prefix + "data.pkl"));
  const std::string pickle_where = join_context(where, *prefix + "data.pkl");
  const PickleGraph state = unpickle(pickle, torch_pickle_policy(), pickle_where);
  const std::vector<TensorRecord> records = decode_state_dict(state, where);
  check_storage_agreement(records, where);
  std::map<std::string, std::vector<std::byte>> storages;
  StateDict dict;
  for (const TensorRecord& record : records) {
    auto found = storages.find(record.storage_key);
    if (found == storages.end()) {
      const std::string member = *prefix + "data/" + record.storage_key;
      const auto index = members.find(member);
      if (index == members.end())
        fail(join_context(where, record.key), "its storage '" + member + "' is not in the archive");
      // Checked before inflating: the pickle says how many bytes the storage holds.
      if (const std::uint64_t declared = zip.declared_size(index->second);
          declared != storage_bytes(record))
        fail(join_context(where, member), "declares " + std::to_string(declared) +
                                              " bytes, expected " +
                                              std::to_string(storage_bytes(record)) + " (" +
                                              std::to_string(record.storage_numel) + " " +
                                              std::string(record.type->torch_dtype) + " elements)");
      found = storages.emplace(record.storage_key, zip.read(index->second)).first;
    }
    dict.tensors.push_back(materialize(record, found->second, where));
  }
  return dict;
}

StateDict read_any(std::span<const std::byte> bytes, std::string_view where,
                   const std::filesystem::path* path) {
  const auto format = detect_torch_format(bytes.first(std::min<std::size_t>(bytes.size(), 8)));
  if (!format) {
    constexpr std::string_view kUstar = "ustar";
    if (bytes.size() > 262 && std::memcmp(bytes.data() + 257, kUstar.data(), kUstar.size()) == 0)
      fail(where, "PyTorch's tar checkpoint format (before 0.4) is not supported");
    fail(where, "not a PyTorch checkpoint (neither the legacy pickle format nor a zip archive)");
  }
  if (*format == TorchFormat::kLegacy) return LegacyReader(bytes, where).read();
  if (path != nullptr) return read_zip(detail::ZipReader::open_file(*path));
  return read_zip(detail::ZipReader::open_memory(bytes, std::string(where)));
}

}  // namespace

std::optional<TorchFormat> detect_torch_format(std::span<const std::byte> head) {
  const auto at = [&](std::size_t i) {
    return i < head.size() ? static_cast<std::uint8_t>(head[i]) : std::uint16_t{0x100};
  };
  if (at(0) == 'P' && at(1) == 'K' && at(2) == 3 && at(3) == 4) return TorchFormat::kZip;
  if (at(0) == 0x80 && at(1) >= 2 && at(1) <= 5 && (at(2) == 0x8a || at(2) == 0x95))
    return TorchFormat::kLegacy;
  return std::nullopt;
}

UnpicklePolicy torch_pickle_policy() {
  UnpicklePolicy policy;
  policy.allowed_globals = {std::string(kOrderedDict), std::string(kRebuildTensorV2),
                            std::string(kRebuildTensor), std::string(kRebuildParameter)};
  for (const StorageType& type : kStorageTypes)
    policy.allowed_globals.emplace_back(type.name);
  policy.allow_persistent_ids = true;
  return policy;
}

StateDict read_torch_checkpoint(const std::filesystem::path& path) {
  const std::vector<std::byte> head = read_file_head(path, 8);
  if (detect_torch_format(head) == TorchFormat::kZip) return read_any(head, path.string(), &path);
  const std::vector<std::byte> bytes = read_file_bytes(path);
  return read_any(bytes, path.string(), nullptr);
}

StateDict read_torch_checkpoint_bytes(std::span<const std::byte> bytes, std::string_view where) {
  return read_any(bytes, where, nullptr);
}

}  // namespace smplsynth::io
