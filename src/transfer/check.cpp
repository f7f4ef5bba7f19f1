#include "smplsynth/transfer/check.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <string>

#include "smplsynth/body/vertex_parts.hpp"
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

double sum(const std::vector<double>& values) {
  double total = 0.0;
  for (const double v : values)
    total += v;
  return total;
}

// Running totals of the robustness checks over a split.
struct RobustnessTotals {
  explicit RobustnessTotals(std::size_t noise_levels) : noise(noise_levels, 0.0) {}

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
void check_order(const PredictMeshes& predict, const TripletBlock& block,
                 const RowMatrixXf& predicted, std::uint64_t seed, std::int64_t first,
                 RobustnessTotals& totals) {
  const Eigen::Index B = block.identity.rows(), V = block.identity.cols() / 3;
  const IndexBlock pi = random_orders(seed, "check.order.identity", first, B, V);
  const IndexBlock sigma = random_orders(seed, "check.order.pose", first, B, V);
  RowMatrixXf identity, pose, shuffled_out, unshuffled, target_pi, target_sigma;
  gather_vertices(block.identity, pi, identity);
  gather_vertices(block.pose, sigma, pose);
  predict(identity, pose, shuffled_out);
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

// D.2 on one block: one run per non-zero noise level.
void check_noise(const PredictMeshes& predict, const TripletBlock& block,
                 const std::vector<double>& plain_pmd, const CheckOptions& options,
                 std::int64_t first, RobustnessTotals& totals) {
  RowMatrixXf noisy_out;
  for (std::size_t level = 0; level < options.noise_sigmas.size(); ++level) {
    const double sigma = options.noise_sigmas[level];
    if (sigma == 0.0) {
      totals.noise[level] += sum(plain_pmd);
      continue;
    }
    predict(block.identity, with_noise(block.pose, sigma, options.seed, first), noisy_out);
    totals.noise[level] += sum(pmd_per_row(noisy_out, block.target));
  }
}

// D.1's results from its totals over n triplets.
OrderCheck order_check(const RobustnessTotals& totals, double n) {
  OrderCheck order;
  order.invariance_mean = totals.invariance / n;
  order.invariance_max = totals.invariance_max;
  order.correspondence_scale = totals.scale / n;
  order.invariance_ratio =
      totals.scale > 0 ? totals.invariance / totals.scale : (totals.invariance > 0 ? 1.0 : 0.0);
  order.identity_order_pmd = totals.identity_order / n;
  order.pose_order_pmd = totals.pose_order / n;
  order.follows_identity_order = order.identity_order_pmd < order.pose_order_pmd;
  order.passed = order.invariance_ratio <= kInvarianceRatioLimit;
  return order;
}

// D.2's results from its totals over n triplets, one per noise level.
std::vector<NoiseCheck> noise_checks(const RobustnessTotals& totals,
                                     const std::vector<double>& sigmas, double n) {
  std::vector<NoiseCheck> noise;
  for (std::size_t level = 0; level < sigmas.size(); ++level)
    noise.push_back({sigmas[level], totals.noise[level] / n});
  return noise;
}

// Per-vertex errors of B predictions (B×3V, stored order) added to `sum` (V, model order).
void add_vertex_errors(const RowMatrixXf& predicted, const RowMatrixXf& target,
                       const std::optional<IndexBlock>& order, Eigen::VectorXd& sum) {
  const Eigen::Index V = predicted.cols() / 3;
  for (Eigen::Index b = 0; b < predicted.rows(); ++b) {
    const Eigen::VectorXd errors =
        vertex_errors(Eigen::Map<const RowMatrixXf>(predicted.row(b).data(), V, 3),
                      Eigen::Map<const RowMatrixXf>(target.row(b).data(), V, 3));
    for (Eigen::Index k = 0; k < V; ++k)
      sum(order ? (*order)(b, k) : k) += errors(k);
  }
}

// Mesh b of a B×3V block (stored order) as V×3 in model order.
RowMatrixXf model_order_mesh(const RowMatrixXf& meshes, Eigen::Index b,
                             const std::optional<IndexBlock>& order) {
  const Eigen::Index V = meshes.cols() / 3;
  RowMatrixXf mesh(V, 3);
  for (Eigen::Index k = 0; k < V; ++k)
    mesh.row(order ? (*order)(b, k) : k) = meshes.block<1, 3>(b, 3 * k);
  return mesh;
}

// The `count` body parts with the largest mean of `error` (V, model order) over their vertices.
std::vector<PartError> worst_parts(const body::Model& model, const Eigen::VectorXd& error,
                                   int count) {
  const std::vector<std::int32_t> part = body::vertex_parts(model.arrays().weights);
  const std::size_t J = model.arrays().joint_names.size();
  std::vector<double> total(J, 0.0);
  std::vector<int> vertices(J, 0);
  for (std::size_t v = 0; v < part.size(); ++v) {
    total[static_cast<std::size_t>(part[v])] += error(static_cast<Eigen::Index>(v));
    ++vertices[static_cast<std::size_t>(part[v])];
  }
  std::vector<PartError> parts;
  for (std::size_t j = 0; j < J; ++j)
    if (vertices[j] > 0) parts.push_back({model.arrays().joint_names[j], total[j] / vertices[j]});
  std::stable_sort(parts.begin(), parts.end(), [](const PartError& a, const PartError& b) {
    return a.mean_error > b.mean_error;
  });
  parts.resize(std::min(parts.size(), static_cast<std::size_t>(std::max(count, 0))));
  return parts;
}

// The split's error map from the subject's per-vertex errors summed over n triplets.
ErrorMap error_map(const body::Model& model, const std::string& method,
                   const Eigen::VectorXd& error_sum, double n, int parts) {
  ErrorMap map;
  map.method = method;
  map.mean_error = error_sum / n;
  map.worst_parts = worst_parts(model, map.mean_error, parts);
  return map;
}

// One method's running totals over a split.
struct RunningMethod {
  explicit RunningMethod(const CheckedMethod& row) : method(row) {}

  const CheckedMethod& method;
  std::vector<ScoredTriplet> scores;
  double vertex_error = 0.0, scaled_pmd = 0.0;        // Σ over the triplets
  double detail_pmd = 0.0;                            // Σ over the triplets, D.3
  std::array<double, kDetailRegionCount> survival{};  // Σ over the triplets with the bump
  std::array<int, kDetailRegionCount> bumps{};
  bool detailed = false;

  void score(const TripletBlock& block, std::int64_t first, const RowMatrixXf& predicted) {
    const std::vector<MeshErrors> errors = mesh_errors_per_row(predicted, block.target);
    for (std::size_t b = 0; b < errors.size(); ++b) {
      ScoredTriplet& s = scores.emplace_back();
      s.sample = first + static_cast<std::int64_t>(b);
      for (int c = 0; c < 4; ++c)
        s.triplet[static_cast<std::size_t>(c)] = block.triplet(static_cast<Eigen::Index>(b), c);
      s.pmd = errors[b].pmd;
      vertex_error += errors[b].mean_vertex_error;
      scaled_pmd += errors[b].scaled_pmd;
    }
  }

  // D.3: `plain` and `with_detail` are the outputs without and with the details (stored order).
  void score_detail(const DetailedBlock& detailed_block, const RowMatrixXf& plain,
                    const RowMatrixXf& with_detail, const std::optional<IndexBlock>& order) {
    detailed = true;
    detail_pmd += sum(pmd_per_row(with_detail, detailed_block.target));
    if (!method.transfers) return;
    for (Eigen::Index b = 0; b < plain.rows(); ++b) {
      const auto u = static_cast<std::size_t>(b);
      const RowMatrixXf without = model_order_mesh(plain, b, order);
      const RowMatrixXf with = model_order_mesh(with_detail, b, order);
      for (int r = 0; r < kDetailRegionCount; ++r) {
        const auto region = static_cast<std::size_t>(r);
        if (!detailed_block.fields[u].present[region]) continue;
        const std::optional<double> kept =
            detail_survival(with, without, detailed_block.normals[u],
                            detailed_block.fields[u].heights[region], detailed_block.untouched[u]);
        if (!kept) continue;
        survival[region] += *kept;
        ++bumps[region];
      }
    }
  }

  MethodCheck finish(std::int64_t N, int ranked) const {
    MethodCheck check;
    const auto n = static_cast<double>(N);
    check.pmd = summarise_pmd(scores, ranked);
    check.mean_vertex_error = vertex_error / n;
    check.scaled_pmd = scaled_pmd / n;
    if (detailed) {
      DetailCheck& detail = check.detail.emplace();
      detail.pmd_mean = detail_pmd / n;
      for (std::size_t r = 0; r < survival.size(); ++r)
        if (bumps[r] > 0) detail.survival[r] = survival[r] / bumps[r];
    }
    return check;
  }
};

// A block of triplets with what the methods' scores need besides its meshes.
struct CheckBlock {
  std::int64_t first = 0;                 // its first triplet's row in the split
  TripletBlock triplets;                  // the meshes, as stored
  std::optional<IndexBlock> order;        // a dataset stored shuffled: the identities' orders
  std::optional<DetailedBlock> detailed;  // D.3: the identities with details
};

// check_split's work on one split: what its blocks are read with, and the running totals.
class SplitChecker {
 public:
  SplitChecker(const body::Model& model, std::span<const CheckedMethod> methods,
               const DatasetSplit& split, const CheckOptions& options)
      : model_(model),
        split_(split),
        options_(options),
        sites_(detail_sites(model)),
        shuffled_(split.reader.has(dataset::Role::kIdentity, "permutation")),
        subject_(&subject_of(methods)),
        error_sum_(Eigen::VectorXd::Zero(model.vertex_count())) {
    for (const CheckedMethod& method : methods) {
      running_.emplace_back(method);
      if (method.checked) robustness_.emplace(options.noise_sigmas.size());
    }
  }

  // Every method on triplets [first, first + count).
  void check_block(std::int64_t first, std::int64_t count) {
    const CheckBlock block = read_block(first, count);
    for (RunningMethod& method : running_)
      check_method(method, block);
  }

  SplitCheck finish() const {
    SplitCheck check;
    check.split = split_.name;
    check.triplets = split_.reader.num_samples();
    const auto n = static_cast<double>(check.triplets);
    for (const RunningMethod& method : running_)
      check.methods.push_back({method.method.key, method.finish(check.triplets, options_.ranked)});
    if (robustness_) {
      check.order = order_check(*robustness_, n);
      check.noise = noise_checks(*robustness_, options_.noise_sigmas, n);
    }
    check.error_map = error_map(model_, subject_->key, error_sum_, n, options_.worst_parts);
    return check;
  }

 private:
  CheckBlock read_block(std::int64_t first, std::int64_t count) const {
    CheckBlock block{first, read_triplets(split_, first, count), {}, {}};
    if (shuffled_) block.order = read_permutation(split_, dataset::Role::kIdentity, first, count);
    if (options_.details)
      block.detailed = add_details(model_, sites_, split_, block.triplets, first, *options_.details,
                                   options_.seed);
    return block;
  }

  // One method on one block: as stored, then (D.3) with the details, then (the checked method)
  // the robustness checks D.1 and D.2.
  void check_method(RunningMethod& running, const CheckBlock& block) {
    const CheckedMethod& method = running.method;
    method.predict(block.triplets.identity, block.triplets.pose, predicted_);
    running.score(block.triplets, block.first, predicted_);
    if (&method == subject_)
      add_vertex_errors(predicted_, block.triplets.target, block.order, error_sum_);
    if (block.detailed) {
      method.predict(block.detailed->identity, block.triplets.pose, detailed_out_);
      running.score_detail(*block.detailed, predicted_, detailed_out_, block.order);
    }
    if (method.checked) {
      const std::vector<double> plain_pmd = pmd_per_row(predicted_, block.triplets.target);
      check_order(method.predict, block.triplets, predicted_, options_.seed, block.first,
                  *robustness_);
      check_noise(method.predict, block.triplets, plain_pmd, options_, block.first, *robustness_);
    }
  }

  const body::Model& model_;
  const DatasetSplit& split_;
  const CheckOptions& options_;
  const DetailSites sites_;
  const bool shuffled_;                 // stored in random vertex orders, with their permutations
  const CheckedMethod* subject_;        // whose per-vertex errors make the error map
  std::vector<RunningMethod> running_;  // one per row of the table, in its order
  std::optional<RobustnessTotals> robustness_;  // of the checked method, when there is one
  Eigen::VectorXd error_sum_;                   // V, model order: Σ of the subject's errors
  RowMatrixXf predicted_, detailed_out_;        // scratch: a method's outputs on a block
};

// Refuses options that no check can run with.
void require_valid_options(const CheckOptions& options) {
  SMPLSYNTH_CHECK(options.batch >= 1);
  for (const double sigma : options.noise_sigmas)
    if (!std::isfinite(sigma) || sigma < 0.0)
      fail("check", "noise level " + std::to_string(sigma) +
                        ": expected a finite standard deviation ≥ 0, in metres");
}

// Refuses a split whose meshes are not of the model's size (made with another model).
void require_model_of(const DatasetSplit& split, const body::Model& model) {
  if (split.reader.vertex_count() != model.vertex_count())
    fail(split.reader.path().string(), split.name + ": meshes of " +
                                           std::to_string(split.reader.vertex_count()) +
                                           " vertices, but the model (" + model.source() +
                                           ") has " + std::to_string(model.vertex_count()) +
                                           "; check needs the model the dataset was made with");
}

// The standard rows' predictions: the identity itself, and the transfer methods' own runs
// (SkeletonTransfer::run, NptNetwork::run take B×3V blocks like PredictMeshes).
PredictMeshes keep_identity() {
  return [](const RowMatrixXf& identity, const RowMatrixXf&, RowMatrixXf& out) { out = identity; };
}
template <class Transfer>
PredictMeshes run_of(Transfer& method) {
  return [&method](const RowMatrixXf& identity, const RowMatrixXf& pose, RowMatrixXf& out) {
    method.run(identity, pose, out);
  };
}

}  // namespace

const CheckedMethod& subject_of(std::span<const CheckedMethod> methods) {
  const auto checked = std::count_if(methods.begin(), methods.end(),
                                     [](const CheckedMethod& m) { return m.checked; });
  SMPLSYNTH_CHECK(checked <= 1);
  const bool has_fit = std::any_of(methods.begin(), methods.end(), [](const CheckedMethod& m) {
    return m.key == std::string_view(kSkeletonFitMethod);
  });
  const auto subject = std::find_if(methods.begin(), methods.end(), [&](const CheckedMethod& m) {
    return checked ? m.checked : m.key == (has_fit ? kSkeletonFitMethod : kSkeletonMethod);
  });
  SMPLSYNTH_CHECK(subject != methods.end());
  return *subject;
}

std::string network_label(NptVariant variant, std::string_view weights) {
  return "NPT " + std::string(to_string(variant)) + " (`" + std::string(weights) + "`)";
}

std::vector<CheckedMethod> standard_methods(const CheckMethods& methods) {
  std::vector<CheckedMethod> table{{.key = kIdentityUnchangedMethod,
                                    .label = "identity mesh unchanged",
                                    .predict = keep_identity(),
                                    .transfers = false}};
  if (methods.skeleton_fit)
    table.push_back({.key = kSkeletonFitMethod,
                     .label = "skeleton-driven (seed C.1)",
                     .predict = run_of(*methods.skeleton_fit)});
  if (methods.maxpool)
    table.push_back({.key = kBaselineMethod,
                     .label = network_label(methods.maxpool->variant(), methods.maxpool_weights),
                     .predict = run_of(*methods.maxpool)});
  if (methods.network)
    table.push_back({.key = kNetworkMethod,
                     .label = network_label(methods.network->variant(), methods.network_weights),
                     .predict = run_of(*methods.network),
                     .checked = true});
  table.push_back({.key = kSkeletonMethod,
                   .label = "skeleton oracle (the data's own joints and weights)",
                   .predict = run_of(methods.skeleton)});
  return table;
}

const MethodCheck* SplitCheck::find(std::string_view key) const {
  for (const KeyedMethodCheck& method : methods)
    if (method.key == key) return &method.check;
  return nullptr;
}

const MethodCheck& SplitCheck::method(std::string_view key) const {
  const MethodCheck* found = find(key);
  SMPLSYNTH_CHECK(found != nullptr);
  return *found;
}

PmdSummary summarise_pmd(const std::vector<ScoredTriplet>& scores, int ranked) {
  if (scores.empty()) fail("check", "no triplets to summarise");
  std::vector<ScoredTriplet> by_pmd = scores;
  std::stable_sort(by_pmd.begin(), by_pmd.end(),
                   [](const ScoredTriplet& a, const ScoredTriplet& b) { return a.pmd < b.pmd; });
  std::vector<double> sorted(by_pmd.size());
  std::transform(by_pmd.begin(), by_pmd.end(), sorted.begin(),
                 [](const ScoredTriplet& s) { return s.pmd; });
  PmdSummary summary;
  for (const ScoredTriplet& s : scores)
    summary.per_triplet.push_back(s.pmd);
  summary.mean = sum(sorted) / static_cast<double>(sorted.size());
  summary.median = quantile(sorted, 0.5);
  summary.p95 = quantile(sorted, 0.95);
  summary.max = sorted.back();
  const auto n = std::min(by_pmd.size(), static_cast<std::size_t>(std::max(ranked, 0)));
  summary.best.assign(by_pmd.begin(), by_pmd.begin() + static_cast<std::ptrdiff_t>(n));
  summary.worst.assign(by_pmd.rbegin(), by_pmd.rbegin() + static_cast<std::ptrdiff_t>(n));
  return summary;
}

SplitCheck check_split(const body::Model& model, std::span<const CheckedMethod> methods,
                       const DatasetSplit& split, const CheckOptions& options) {
  require_valid_options(options);
  require_model_of(split, model);
  SplitChecker checker(model, methods, split, options);
  const std::int64_t N = split.reader.num_samples();
  for (std::int64_t first = 0; first < N; first += options.batch) {
    const std::int64_t count = std::min<std::int64_t>(options.batch, N - first);
    checker.check_block(first, count);
    if (options.progress) options.progress(count);
  }
  return checker.finish();
}

SplitCheck check_split(const CheckMethods& methods, const DatasetSplit& split,
                       const CheckOptions& options) {
  return check_split(methods.skeleton.model(), standard_methods(methods), split, options);
}

TripletMeshes transfer_triplet(const PredictMeshes& predict, const DatasetSplit& split,
                               std::int64_t sample) {
  // The method runs on the meshes as stored (as check_split scores them); the pictures need
  // model order, which dataset::read_triplet gives for the inputs and the target.
  const TripletBlock block = read_triplets(split, sample, 1);
  RowMatrixXf predicted, model_order;
  predict(block.identity, block.pose, predicted);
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

TripletMeshes transfer_triplet(NptNetwork& network, const DatasetSplit& split,
                               std::int64_t sample) {
  return transfer_triplet(run_of(network), split, sample);
}

UserTransfer transfer_user_identity(const CheckMethods& methods,
                                    const Eigen::Ref<const RowMatrixXf>& identity,
                                    const DatasetSplit& split, std::int64_t sample) {
  const dataset::Triplet triplet = dataset::read_triplet(split, sample);
  UserTransfer out;
  out.skeleton = methods.skeleton.transfer(identity, triplet.pose);
  if (methods.network) out.network = methods.network->transfer(identity, triplet.pose);
  out.pose = triplet.pose;
  return out;
}

}  // namespace smplsynth::transfer
