#include "smplsynth/transfer/check.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/transfer/metrics.hpp"

namespace smplsynth::transfer {
namespace {

using dataset::DatasetSplit;
using dataset::gather_vertices;
using dataset::IndexBlock;
using dataset::scatter_vertices;
using dataset::TripletBlock;

// Value at fraction q ∈ [0, 1] of sorted values: linear interpolation between the ranks
// (numpy.percentile's default).
double quantile(const std::vector<double>& sorted, double q) {
  const double rank = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (rank - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

// B random orders of V vertices, one per sample [first, first + B), from the stream `purpose`.
IndexBlock random_orders(std::uint64_t seed, const char* purpose, std::int64_t first,
                         Eigen::Index B, Eigen::Index V) {
  IndexBlock orders(B, V);
  for (Eigen::Index b = 0; b < B; ++b) {
    RandomStream stream(seed, purpose, static_cast<std::uint64_t>(first + b));
    random_permutation(stream,
                       std::span<std::int32_t>(orders.row(b).data(), static_cast<std::size_t>(V)));
  }
  return orders;
}

// meshes + σ·N(0, 1) on every coordinate, one stream per sample.
RowMatrixXf with_noise(const RowMatrixXf& meshes, double sigma, std::uint64_t seed,
                       std::int64_t first) {
  RowMatrixXf noisy = meshes;
  for (Eigen::Index b = 0; b < noisy.rows(); ++b) {
    RandomStream stream(seed, "check.noise", static_cast<std::uint64_t>(first + b));
    for (Eigen::Index c = 0; c < noisy.cols(); ++c)
      noisy(b, c) = static_cast<float>(noisy(b, c) + sigma * stream.normal());
  }
  return noisy;
}

void append_scores(std::vector<ScoredTriplet>& scores, const TripletBlock& block,
                   std::int64_t first, const std::vector<double>& pmd_values) {
  for (std::size_t b = 0; b < pmd_values.size(); ++b) {
    ScoredTriplet& s = scores.emplace_back();
    s.sample = first + static_cast<std::int64_t>(b);
    for (int c = 0; c < 4; ++c)
      s.triplet[static_cast<std::size_t>(c)] = block.triplet(static_cast<Eigen::Index>(b), c);
    s.pmd = pmd_values[b];
  }
}

double sum(const std::vector<double>& values) {
  double total = 0.0;
  for (const double v : values)
    total += v;
  return total;
}

// Running totals of the robustness checks over a split.
struct RobustnessTotals {
  double invariance = 0.0, invariance_max = 0.0, scale = 0.0, identity_order = 0.0,
         pose_order = 0.0;
  std::vector<double> noise;  // Σ PMD per noise level
};

// Σ over the B meshes (B×3V) of 2·(mean over x, y, z of the variance over vertices): the
// expected PMD between a mesh and itself in a random vertex order.
double correspondence_scale(const RowMatrixXf& meshes) {
  const Eigen::Index V = meshes.cols() / 3;
  double total = 0.0;
  for (Eigen::Index b = 0; b < meshes.rows(); ++b) {
    const Eigen::Map<const RowMatrixXf> mesh(meshes.row(b).data(), V, 3);
    const Eigen::MatrixXd centred =
        mesh.cast<double>().rowwise() - mesh.cast<double>().colwise().mean();
    total += 2.0 * centred.squaredNorm() / (3.0 * static_cast<double>(V));
  }
  return total;
}

// D.1 on one block: shuffle both inputs, run, compare (check.hpp, OrderCheck).
void check_order(NptNetwork& network, const TripletBlock& block, const RowMatrixXf& predicted,
                 std::uint64_t seed, std::int64_t first, RobustnessTotals& totals) {
  const Eigen::Index B = block.identity.rows(), V = block.identity.cols() / 3;
  const IndexBlock pi = random_orders(seed, "check.order.identity", first, B, V);
  const IndexBlock sigma = random_orders(seed, "check.order.pose", first, B, V);
  RowMatrixXf identity, pose, shuffled_out, unshuffled, target_pi, target_sigma;
  gather_vertices(block.identity, pi, identity);
  gather_vertices(block.pose, sigma, pose);
  network.run(identity, pose, shuffled_out);
  scatter_vertices(shuffled_out, pi, unshuffled);
  gather_vertices(block.target, pi, target_pi);
  gather_vertices(block.target, sigma, target_sigma);
  const std::vector<double> invariance = pmd_per_row(unshuffled, predicted);
  totals.invariance += sum(invariance);
  totals.invariance_max =
      std::max(totals.invariance_max, *std::max_element(invariance.begin(), invariance.end()));
  totals.scale += correspondence_scale(predicted);
  totals.identity_order += sum(pmd_per_row(shuffled_out, target_pi));
  totals.pose_order += sum(pmd_per_row(shuffled_out, target_sigma));
}

// D.2 on one block: one network run per non-zero noise level.
void check_noise(NptNetwork& network, const TripletBlock& block,
                 const std::vector<double>& network_pmd, const CheckOptions& options,
                 std::int64_t first, RobustnessTotals& totals) {
  RowMatrixXf noisy_out;
  for (std::size_t level = 0; level < options.noise_sigmas.size(); ++level) {
    const double sigma = options.noise_sigmas[level];
    if (sigma == 0.0) {
      totals.noise[level] += sum(network_pmd);
      continue;
    }
    network.run(block.identity, with_noise(block.pose, sigma, options.seed, first), noisy_out);
    totals.noise[level] += sum(pmd_per_row(noisy_out, block.target));
  }
}

}  // namespace

PmdSummary summarise_pmd(const std::vector<ScoredTriplet>& scores, int ranked) {
  if (scores.empty()) fail("check", "no triplets to summarise");
  std::vector<ScoredTriplet> by_pmd = scores;
  std::stable_sort(by_pmd.begin(), by_pmd.end(),
                   [](const ScoredTriplet& a, const ScoredTriplet& b) { return a.pmd < b.pmd; });
  std::vector<double> sorted(by_pmd.size());
  std::transform(by_pmd.begin(), by_pmd.end(), sorted.begin(),
                 [](const ScoredTriplet& s) { return s.pmd; });
  PmdSummary summary;
  summary.mean = sum(sorted) / static_cast<double>(sorted.size());
  summary.median = quantile(sorted, 0.5);
  summary.p95 = quantile(sorted, 0.95);
  summary.max = sorted.back();
  const auto n = std::min(by_pmd.size(), static_cast<std::size_t>(std::max(ranked, 0)));
  summary.best.assign(by_pmd.begin(), by_pmd.begin() + static_cast<std::ptrdiff_t>(n));
  summary.worst.assign(by_pmd.rbegin(), by_pmd.rbegin() + static_cast<std::ptrdiff_t>(n));
  return summary;
}

SplitCheck check_split(NptNetwork& network, NptNetwork* baseline, const DatasetSplit& split,
                       const CheckOptions& options) {
  SMPLSYNTH_CHECK(options.batch >= 1);
  for (const double sigma : options.noise_sigmas)
    if (!std::isfinite(sigma) || sigma < 0.0)
      fail("check", "noise level " + std::to_string(sigma) +
                        ": expected a finite standard deviation ≥ 0, in metres");
  const std::int64_t N = split.reader.num_samples();
  std::vector<ScoredTriplet> network_scores, identity_scores, baseline_scores;
  RobustnessTotals totals;
  totals.noise.assign(options.noise_sigmas.size(), 0.0);
  RowMatrixXf predicted, baseline_out;
  for (std::int64_t first = 0; first < N; first += options.batch) {
    const std::int64_t count = std::min<std::int64_t>(options.batch, N - first);
    const TripletBlock block = read_triplets(split, first, count);
    // 1. The network and the baselines, as stored.
    network.run(block.identity, block.pose, predicted);
    const std::vector<double> network_pmd = pmd_per_row(predicted, block.target);
    append_scores(network_scores, block, first, network_pmd);
    append_scores(identity_scores, block, first, pmd_per_row(block.identity, block.target));
    if (baseline) {
      baseline->run(block.identity, block.pose, baseline_out);
      append_scores(baseline_scores, block, first, pmd_per_row(baseline_out, block.target));
    }
    // 2. Robustness: vertex order (D.1) and pose noise (D.2).
    check_order(network, block, predicted, options.seed, first, totals);
    check_noise(network, block, network_pmd, options, first, totals);
    if (options.progress) options.progress(count);
  }

  SplitCheck check;
  check.split = split.name;
  check.triplets = N;
  check.network = summarise_pmd(network_scores, options.ranked);
  check.identity_unchanged = summarise_pmd(identity_scores, options.ranked);
  if (baseline) check.baseline = summarise_pmd(baseline_scores, options.ranked);
  const auto n = static_cast<double>(N);
  check.order.invariance_mean = totals.invariance / n;
  check.order.invariance_max = totals.invariance_max;
  check.order.correspondence_scale = totals.scale / n;
  check.order.invariance_ratio =
      totals.scale > 0 ? totals.invariance / totals.scale : (totals.invariance > 0 ? 1.0 : 0.0);
  check.order.identity_order_pmd = totals.identity_order / n;
  check.order.pose_order_pmd = totals.pose_order / n;
  check.order.follows_identity_order = check.order.identity_order_pmd < check.order.pose_order_pmd;
  check.order.passed = check.order.invariance_ratio <= kInvarianceRatioLimit;
  for (std::size_t level = 0; level < options.noise_sigmas.size(); ++level)
    check.noise.push_back({options.noise_sigmas[level], totals.noise[level] / n});
  return check;
}

TripletMeshes transfer_triplet(NptNetwork& network, const DatasetSplit& split,
                               std::int64_t sample) {
  // The network runs on the meshes as stored (as check_split scores them); the pictures need
  // model order, which dataset::read_triplet gives for the inputs and the target.
  const TripletBlock block = read_triplets(split, sample, 1);
  RowMatrixXf predicted, model_order;
  network.run(block.identity, block.pose, predicted);
  if (split.reader.has(dataset::Role::kIdentity, "permutation")) {
    scatter_vertices(predicted, read_permutation(split, dataset::Role::kIdentity, sample, 1),
                     model_order);
    predicted.swap(model_order);
  }
  dataset::Triplet triplet = dataset::read_triplet(split, sample);
  const auto V = static_cast<Eigen::Index>(triplet.identity.rows());
  return {std::move(triplet.identity), std::move(triplet.pose),
          Eigen::Map<const RowMatrixXf>(predicted.data(), V, 3), std::move(triplet.target)};
}

}  // namespace smplsynth::transfer
