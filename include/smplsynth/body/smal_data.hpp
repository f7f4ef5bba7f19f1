// SMAL's second file, smal_CVPR2017_data.pkl (Zuffi et al., CVPR 2017): the shapes of the 41 toy
// animals the model was learnt from and the means of its five families, as betas of the model.
// A Python 2 pickle (protocol 2, byte strings as latin1) of a dict of numpy float64 arrays under
// the keys toys_betas (41,41), cluster_means (5,41) and cluster_cov (5,41,41) (SMAL's demo.py and
// the loaders built on it, e.g. SMALify, read the first two; nothing here needs the third).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

#include "smplsynth/body/default_body.hpp"

namespace smplsynth::body {

// The identities of a SMAL data pickle: toys_betas (N,K) as N×K and, when the key is there,
// cluster_means (M,K) as M×K (else 0×K); any float or integer dtype, float32 here. Read with the
// unpickler's SMPL policy (numpy arrays only are decoded; nothing is executed). Error naming
// `where` and the key for a root that is not a dict, toys_betas missing, a value that is not a
// numeric array, an array that is not 2-d with at least one row and one column, cluster_means of
// another K than toys_betas, and a value that is not a finite float32 (its row and column).
AnimalIdentities parse_smal_data(std::span<const std::byte> bytes, std::string_view where);

// parse_smal_data of the file's bytes, naming the file.
AnimalIdentities read_smal_data(const std::filesystem::path& path);

}  // namespace smplsynth::body
