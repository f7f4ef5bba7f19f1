// The report of `smplsynth check`: a Markdown page laid out like the seed's Table 4, and the same
// numbers as JSON (docs/transfer.md describes both).
#pragma once

#include <string>
#include <vector>

#include "smplsynth/transfer/check.hpp"

namespace smplsynth::transfer {

// What was checked, as the report names it.
struct CheckedNetwork {
  std::string weights;         // as the user named the file
  std::string weights_sha256;  // of the file
  std::string variant;         // "original", "maxpool"
  std::string widths;          // NptWidths::to_string()
};

struct CheckReport {
  std::string dataset;                    // the dataset folder, as given
  CheckedNetwork network;                 // the checked network
  std::vector<CheckedNetwork> baselines;  // 0 or 1: SplitCheck::baseline's network
  std::vector<SplitCheck> splits;
  std::string contact_sheet;  // file name of the picture beside the report, or empty
  double seconds = 0.0;       // wall time of the whole check
};

// Markdown (PMD printed ×10⁴, in m² as the papers do): the Table 4 comparison, then per split the
// distribution, the worst pairs, and the D.1 / D.2 robustness tables.
std::string check_markdown(const CheckReport& report);

// The same content as one JSON object, PMD in m² (unscaled); keys in docs/transfer.md.
std::string check_json(const CheckReport& report);

}  // namespace smplsynth::transfer
