// numpy, chumpy and scipy objects as they appear in pickled SMPL model files.
//
// The official SMPL .pkl files (docs/model-files.md) hold numpy arrays, chumpy `Ch` objects
// wrapping numpy arrays (the array is the `x` entry of the Ch's state dict), scipy.sparse csc
// matrices, and chumpy expressions (such as `J`) that smplsynth never evaluates.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/pickle.hpp"

namespace smplsynth::io {

// The globals a pickled SMPL-family model may use: numpy array and dtype reconstruction, numpy
// scalars, chumpy (Ch and its expression classes, which stay inert), scipy csc/csr matrices
// (old module paths `scipy.sparse.csc` and new `scipy.sparse._csc`), set, and the builtins Python
// 3 uses to spell bytes at protocol 2.
UnpicklePolicy smpl_pickle_policy();

// A scipy.sparse matrix in compressed form (CSC: indptr over columns; CSR: over rows).
struct SparseArray {
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  bool column_major = true;  // csc_matrix when true, csr_matrix when false
  NdArray data;              // nnz values
  NdArray indices;           // nnz row (CSC) or column (CSR) indices
  NdArray indptr;            // cols + 1 (CSC) or rows + 1 (CSR) offsets
};

// The array held by `ref`: a numpy ndarray, a numpy scalar, or a chumpy Ch wrapping one.
// nullopt when `ref` is none of these; Error (naming `where`) when it is one but malformed
// (object dtype, data of the wrong length, a bad state tuple).
std::optional<NdArray> decode_ndarray(const PickleGraph& graph, PickleRef ref,
                                      std::string_view where);

// The matrix held by `ref` when it is a scipy csc_matrix or csr_matrix; nullopt otherwise.
std::optional<SparseArray> decode_sparse(const PickleGraph& graph, PickleRef ref,
                                         std::string_view where);

}  // namespace smplsynth::io
