#include "smplsynth/body/model_file.hpp"

#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/io/numpy_pickle.hpp"

namespace smplsynth::body {
namespace {

constexpr std::int64_t kUint32Root = 4294967295;

// One model array from either file kind: dense, or (J_regressor in .pkl files) sparse.
struct Entry {
  std::optional<io::NdArray> dense{};
  std::optional<io::SparseArray> sparse{};
};

// Looks up model keys in a file, decoding an entry only when it is asked for (a .pkl's other
// objects, such as chumpy expressions, are never touched).
using EntryLookup = std::function<std::optional<Entry>(const std::string& key)>;

class ModelReader {
 public:
  ModelReader(std::string source, EntryLookup lookup)
      : source_(std::move(source)), lookup_(std::move(lookup)) {}

  ModelArrays read() const {
    ModelArrays a;
    a.v_template = dense_matrix("v_template", dense("v_template"), 2);
    a.shapedirs = dense_matrix("shapedirs", dense("shapedirs"), 3);
    if (std::optional<Entry> posedirs = lookup_("posedirs")) {
      if (!posedirs->dense) fail(where("posedirs"), "expected a dense array, got a sparse matrix");
      a.posedirs = dense_matrix("posedirs", *posedirs->dense, 3);
    }
    a.parents = parents();
    a.j_regressor = sparse_matrix("J_regressor");
    a.weights = sparse_matrix("weights");
    a.faces = faces();
    a.joint_names = joint_names(a.parents);
    a.expression_count =
        expression_count_of(family_of_tree(a.parents), static_cast<int>(a.shapedirs.cols()));
    read_hands(a);
    if (a.posedirs.rows() == 0) a.posedirs.resize(a.v_template.size(), 0);
    return a;
  }

  // The arrays again in double, for the reference forward pass (after read() has checked them).
  ReferenceModel read_reference(const ModelArrays& checked) const {
    ReferenceModel r;
    r.v_template = dense_matrix<RowMatrixXd>("v_template", dense("v_template"), 2);
    r.shapedirs = dense_matrix<RowMatrixXd>("shapedirs", dense("shapedirs"), 3);
    r.posedirs = checked.posedirs.cols() == 0
                     ? RowMatrixXd(r.v_template.size(), 0)
                     : dense_matrix<RowMatrixXd>("posedirs", dense("posedirs"), 3);
    auto regressor = nonzeros<double>("J_regressor");
    std::stable_sort(regressor.triplets.begin(), regressor.triplets.end(),
                     [](const auto& x, const auto& y) { return x.col() < y.col(); });
    for (const Eigen::Triplet<double>& t : regressor.triplets)
      r.j_regressor.push_back({static_cast<int>(t.row()), static_cast<int>(t.col()), t.value()});
    const auto weights = nonzeros<double>("weights");
    r.weights = RowMatrixXd::Zero(weights.rows, weights.cols);
    for (const Eigen::Triplet<double>& t : weights.triplets)
      r.weights(t.row(), t.col()) = t.value();
    r.parents = checked.parents;
    return r;
  }

 private:
  std::string where(const std::string& key) const { return join_context(source_, key); }

  Entry required(const std::string& key) const {
    std::optional<Entry> entry = lookup_(key);
    if (!entry) fail(source_, "missing key '" + key + "'");
    return std::move(*entry);
  }

  io::NdArray dense(const std::string& key) const {
    Entry entry = required(key);
    if (!entry.dense) fail(where(key), "expected a dense array, got a sparse matrix");
    return std::move(*entry.dense);
  }

  // A (V,3) array (dims 2) or a (V,3,K) array (dims 3) as a row-major V×3 or 3V×K matrix.
  template <class Matrix = RowMatrixXf>
  Matrix dense_matrix(const std::string& key, const io::NdArray& array, std::size_t dims) const {
    using Scalar = typename Matrix::Scalar;
    const bool ok = array.shape.size() == dims && array.shape[1] == 3;
    if (!ok)
      fail(where(key), std::string("expected ") + (dims == 2 ? "(V,3)" : "(V,3,K)") + ", got " +
                           array.shape_string());
    const std::int64_t rows = dims == 2 ? array.shape[0] : array.shape[0] * 3;
    const std::int64_t cols = dims == 2 ? 3 : array.shape[2];
    const std::vector<Scalar> values = io::to_c_order<Scalar>(array, where(key));
    return Eigen::Map<const Matrix>(values.data(), rows, cols);
  }

  // J_regressor (J,V) or weights (V,J), dense or sparse, with zeros dropped.
  SparseRowMatrixXf sparse_matrix(const std::string& key) const {
    const auto [rows, cols, triplets] = nonzeros<float>(key);
    SparseRowMatrixXf matrix(rows, cols);
    matrix.setFromTriplets(triplets.begin(), triplets.end());
    matrix.makeCompressed();
    return matrix;
  }

  template <class Scalar>
  struct Nonzeros {
    std::int64_t rows = 0, cols = 0;
    std::vector<Eigen::Triplet<Scalar>> triplets;  // in storage order (dense: row-major)
  };

  template <class Scalar>
  Nonzeros<Scalar> nonzeros(const std::string& key) const {
    Entry entry = required(key);
    Nonzeros<Scalar> out;
    if (entry.dense) {
      if (entry.dense->shape.size() != 2)
        fail(where(key), "expected a 2-d array, got " + entry.dense->shape_string());
      out.rows = entry.dense->shape[0];
      out.cols = entry.dense->shape[1];
      const std::vector<Scalar> values = io::to_c_order<Scalar>(*entry.dense, where(key));
      for (std::int64_t r = 0; r < out.rows; ++r)
        for (std::int64_t c = 0; c < out.cols; ++c)
          if (values[r * out.cols + c] != Scalar(0))
            out.triplets.emplace_back(r, c, values[r * out.cols + c]);
    } else {
      out.rows = entry.sparse->rows;
      out.cols = entry.sparse->cols;
      out.triplets = sparse_triplets<Scalar>(*entry.sparse, where(key));
    }
    if (out.rows > std::numeric_limits<int>::max() || out.cols > std::numeric_limits<int>::max())
      fail(where(key), "matrix too large");
    return out;
  }

  template <class Scalar>
  static std::vector<Eigen::Triplet<Scalar>> sparse_triplets(const io::SparseArray& s,
                                                             const std::string& where) {
    const std::vector<Scalar> data = io::to_c_order<Scalar>(s.data, where);
    const std::vector<std::int64_t> indices = io::to_c_order<std::int64_t>(s.indices, where);
    const std::vector<std::int64_t> indptr = io::to_c_order<std::int64_t>(s.indptr, where);
    const std::int64_t outer = s.column_major ? s.cols : s.rows;
    const std::int64_t inner = s.column_major ? s.rows : s.cols;
    if (static_cast<std::int64_t>(indptr.size()) != outer + 1 || indices.size() != data.size())
      fail(where, "sparse matrix: indptr must have " + std::to_string(outer + 1) +
                      " entries and indices as many as data");
    if (indptr.front() != 0 || indptr.back() != static_cast<std::int64_t>(data.size()))
      fail(where, "sparse matrix: indptr must run from 0 to the number of nonzeros");
    std::vector<Eigen::Triplet<Scalar>> triplets;
    for (std::int64_t o = 0; o < outer; ++o) {
      if (indptr[o] > indptr[o + 1]) fail(where, "sparse matrix: indptr must not decrease");
      for (std::int64_t i = indptr[o]; i < indptr[o + 1]; ++i) {
        if (indices[i] < 0 || indices[i] >= inner)
          fail(where, "sparse matrix: index " + std::to_string(indices[i]) + " out of range");
        if (data[i] == Scalar(0)) continue;
        const std::int64_t r = s.column_major ? indices[i] : o;
        const std::int64_t c = s.column_major ? o : indices[i];
        triplets.emplace_back(r, c, data[i]);
      }
    }
    return triplets;
  }

  std::vector<int> parents() const {
    const io::NdArray table = dense("kintree_table");
    if (table.shape.size() != 2 || table.shape[0] != 2)
      fail(where("kintree_table"), "expected (2,J), got " + table.shape_string());
    const std::vector<std::int64_t> values =
        io::to_c_order<std::int64_t>(table, where("kintree_table"));
    std::vector<int> parents(table.shape[1]);
    for (std::size_t j = 0; j < parents.size(); ++j) {
      const std::int64_t parent = values[j];
      if (parent == kUint32Root || parent == -1)
        parents[j] = -1;
      else if (parent < 0 || parent >= static_cast<std::int64_t>(parents.size()))
        fail(where("kintree_table"), "parent of joint " + std::to_string(j) + " is " +
                                         std::to_string(parent) + ", not a joint");
      else
        parents[j] = static_cast<int>(parent);
    }
    return parents;
  }

  // Our npz files name the joints; official files do not, and get their family's names (a tree
  // none of the family has gets joint_<j>).
  std::vector<std::string> joint_names(std::span<const int> parents) const {
    const int J = static_cast<int>(parents.size());
    if (std::optional<Entry> entry = lookup_("joint_names")) {
      if (!entry->dense) fail(where("joint_names"), "expected a text array");
      std::vector<std::string> names = io::to_strings(*entry->dense, where("joint_names"));
      if (static_cast<int>(names.size()) != J)
        fail(where("joint_names"),
             "expected " + std::to_string(J) + " names, got " + std::to_string(names.size()));
      return names;
    }
    if (const std::optional<ModelFamily> family = family_of_tree(parents)) {
      const auto names = family_layout(*family).joint_names;
      return {names.begin(), names.end()};
    }
    std::vector<std::string> names;
    for (int j = 0; j < J; ++j)
      names.push_back("joint_" + std::to_string(j));
    return names;
  }

  // The dense array `key` as float32 in C order, which must have `shape`; nullopt when absent.
  std::optional<std::vector<float>> optional_values(const std::string& key,
                                                    const std::vector<std::int64_t>& shape) const {
    const std::optional<Entry> entry = lookup_(key);
    if (!entry) return std::nullopt;
    if (!entry->dense) fail(where(key), "expected a dense array, got a sparse matrix");
    if (entry->dense->shape != shape)
      fail(where(key),
           "expected " + io::shape_string(shape) + ", got " + entry->dense->shape_string());
    return io::to_c_order<float>(*entry->dense, where(key));
  }

  // Hand PCA: hands_componentsl/r and hands_meanl/r (SMPL+H's merged pkl, SMPL-X), or MANO's
  // one hand's hands_components and hands_mean, kept as the right hand's.
  void read_hands(ModelArrays& a) const {
    constexpr std::int64_t n = kHandPoseSize;
    const bool two_hands = lookup_("hands_componentsr") || lookup_("hands_meanr");
    const auto read_hand = [&](const std::string& suffix, RowMatrixXf& components,
                               Eigen::VectorXf& mean) {
      if (const auto values = optional_values("hands_components" + suffix, {n, n}))
        components = Eigen::Map<const RowMatrixXf>(values->data(), n, n);
      if (const auto values = optional_values("hands_mean" + suffix, {n}))
        mean = Eigen::Map<const Eigen::VectorXf>(values->data(), n);
    };
    read_hand("l", a.hands_components_left, a.hands_mean_left);
    read_hand(two_hands ? "r" : "", a.hands_components_right, a.hands_mean_right);
  }

  FaceMatrix faces() const {
    const io::NdArray f = dense("f");
    if (f.shape.size() != 2 || f.shape[1] != 3)
      fail(where("f"), "expected (F,3), got " + f.shape_string());
    if (f.dtype == io::DType::kFloat32 || f.dtype == io::DType::kFloat64 ||
        f.dtype == io::DType::kBool)
      fail(where("f"), "expected an integer array, got " + std::string(io::to_string(f.dtype)));
    const std::vector<std::int32_t> values = io::to_c_order<std::int32_t>(f, where("f"));
    return Eigen::Map<const FaceMatrix>(values.data(), f.shape[0], 3);
  }

  std::string source_;
  EntryLookup lookup_;
};

bool starts_with(const std::vector<std::byte>& bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() &&
         std::memcmp(bytes.data(), prefix.data(), prefix.size()) == 0;
}

ModelReader npz_reader(const std::filesystem::path& path) {
  auto arrays = std::make_shared<io::NpzArrays>(io::read_npz(path));
  const EntryLookup lookup = [arrays](const std::string& key) -> std::optional<Entry> {
    const auto found = arrays->find(key);
    if (found == arrays->end()) return std::nullopt;
    return Entry{.dense = found->second};
  };
  return ModelReader(path.string(), lookup);
}

ModelReader pkl_reader(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  const std::string source = path.string();
  const auto graph =
      std::make_shared<io::PickleGraph>(io::unpickle(bytes, io::smpl_pickle_policy(), source));
  if (graph->at(graph->root()).kind != io::PickleKind::kDict)
    fail(source, "expected a pickled dict of model arrays, got a " +
                     std::string(io::to_string(graph->at(graph->root()).kind)));
  const EntryLookup lookup = [graph, source](const std::string& key) -> std::optional<Entry> {
    const auto ref = graph->find(graph->root(), key);
    if (!ref) return std::nullopt;
    const std::string where = join_context(source, key);
    if (auto sparse = io::decode_sparse(*graph, *ref, where)) return Entry{.sparse = *sparse};
    if (auto dense = io::decode_ndarray(*graph, *ref, where)) return Entry{.dense = *dense};
    fail(where,
         "expected a numpy array, chumpy Ch or scipy sparse matrix, got " +
             (graph->class_name(*ref).empty() ? std::string(io::to_string(graph->at(*ref).kind))
                                              : std::string(graph->class_name(*ref))));
  };
  return ModelReader(source, lookup);
}

template <class T>
io::NdArray array_of(const std::vector<T>& values, std::vector<std::int64_t> shape) {
  return io::make_ndarray<T>(std::span<const T>(values), std::move(shape));
}

std::optional<ModelFileFormat> format_of(const std::vector<std::byte>& head) {
  if (starts_with(head, "PK\x03\x04") || starts_with(head, "PK\x05\x06"))
    return ModelFileFormat::kNpz;
  // Protocol 2+ pickles start with PROTO (0x80); protocol 0/1 dicts with MARK or EMPTY_DICT.
  if (starts_with(head, "\x80") || starts_with(head, "(") || starts_with(head, "}"))
    return ModelFileFormat::kPickle;
  return std::nullopt;
}

ModelFileFormat expect_format(const std::vector<std::byte>& head,
                              const std::filesystem::path& path) {
  const std::optional<ModelFileFormat> format = format_of(head);
  if (!format)
    fail(path.string(), "not an SMPL model file (expected an .npz archive or a .pkl pickle)");
  return *format;
}

ModelReader reader_for(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = io::read_file_bytes(path);
  if (expect_format(bytes, path) == ModelFileFormat::kNpz) return npz_reader(path);
  return pkl_reader(path, bytes);
}

// The hand PCA under the official keys: MANO's one hand (kept as the right) as hands_components
// and hands_mean, the others' as hands_componentsl/r and hands_meanl/r; nothing for empty arrays.
void add_hands(const ModelArrays& a, bool mano, io::NpzArrays& out) {
  constexpr std::int64_t n = kHandPoseSize;
  const auto add = [&](const std::string& suffix, const RowMatrixXf& components,
                       const Eigen::VectorXf& mean) {
    if (components.size() != 0)
      out["hands_components" + suffix] = array_of(
          std::vector<float>(components.data(), components.data() + components.size()), {n, n});
    if (mean.size() != 0)
      out["hands_mean" + suffix] =
          array_of(std::vector<float>(mean.data(), mean.data() + mean.size()), {n});
  };
  add("l", a.hands_components_left, a.hands_mean_left);
  add(mano ? "" : "r", a.hands_components_right, a.hands_mean_right);
}

}  // namespace

std::string_view to_string(ModelFileFormat format) {
  return format == ModelFileFormat::kNpz ? "npz (numpy zip archive)" : "pkl (Python pickle)";
}

ModelFileFormat detect_model_format(const std::filesystem::path& path) {
  return expect_format(io::read_file_head(path, 4), path);
}

Model load_model(const std::filesystem::path& path) {
  return naming_memory(path.string(), "reading it",
                       [&] { return Model(reader_for(path).read(), path.string()); });
}

ReferenceModel load_reference_model(const std::filesystem::path& path) {
  const ModelReader reader = reader_for(path);
  ModelArrays arrays = reader.read();
  const Model checked(arrays, path.string());  // the same checks as load_model
  return reader.read_reference(checked.arrays());
}

io::NpzArrays model_file_arrays(const Model& model) {
  const ModelArrays& a = model.arrays();
  const std::int64_t V = model.vertex_count(), J = model.joint_count();
  io::NpzArrays out;
  const auto flat = [](const RowMatrixXf& m) {
    return std::vector<float>(m.data(), m.data() + m.size());
  };
  const auto dense = [](const SparseRowMatrixXf& m) {
    const RowMatrixXf d = RowMatrixXf(m);
    return std::vector<float>(d.data(), d.data() + d.size());
  };
  out["v_template"] = array_of(flat(a.v_template), {V, 3});
  out["shapedirs"] = array_of(flat(a.shapedirs), {V, 3, a.shapedirs.cols()});
  if (a.posedirs.cols() != 0)
    out["posedirs"] = array_of(flat(a.posedirs), {V, 3, a.posedirs.cols()});
  out["J_regressor"] = array_of(dense(a.j_regressor), {J, V});
  out["weights"] = array_of(dense(a.weights), {V, J});
  std::vector<std::uint32_t> kintree(2 * J);
  for (std::int64_t j = 0; j < J; ++j) {
    kintree[j] = a.parents[j] < 0 ? static_cast<std::uint32_t>(kUint32Root)
                                  : static_cast<std::uint32_t>(a.parents[j]);
    kintree[J + j] = static_cast<std::uint32_t>(j);
  }
  out["kintree_table"] = array_of(kintree, {2, J});
  const std::vector<std::uint32_t> faces(a.faces.data(), a.faces.data() + a.faces.size());
  out["f"] = array_of(faces, {a.faces.rows(), 3});
  out["joint_names"] = io::make_text_array(a.joint_names);
  add_hands(a, model.family() == ModelFamily::kMano, out);
  return out;
}

void save_model_npz(const Model& model, const std::filesystem::path& path,
                    io::NpzCompression compression) {
  io::write_npz(path, model_file_arrays(model), compression);
}

}  // namespace smplsynth::body
