// libFuzzer target: parse_manifest and plan_from_json on arbitrary bytes.
//
// Contract under test (manifest.hpp, plan.hpp): `verify`, `--resume` and `--force` read
// DIR/manifest.json, which may come from anywhere. Any input either parses or throws
// smplsynth::Error; nothing else may escape. A plan that parses must be one that can be made:
// it re-serialises to the same text, its shards cover every split, and the first triplets of every
// split pair two different identities and poses inside the split's sets (no hang, no crash).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/shard_writer.hpp"

namespace {

using namespace smplsynth::dataset;

void check_plan(const Plan& plan, const std::string& text) {
  if (plan_json(plan) != text) std::abort();
  std::int64_t samples = 0, planned = 0;
  for (const ShardSpan& span : plan_shards(plan))
    samples += span.count;
  for (const SplitPlan& split : plan.splits) {
    planned += split.triplets;
    for (std::int64_t n = 0; n < std::min<std::int64_t>(split.triplets, 4); ++n) {
      const TripletDraw t = draw_triplet(plan, split, n);
      if (t.identity == t.pose_identity || t.identity_pose == t.pose) std::abort();
      if (!split.identities.contains(t.identity) || !split.identities.contains(t.pose_identity) ||
          !split.poses.contains(t.identity_pose) || !split.poses.contains(t.pose))
        std::abort();
    }
  }
  if (samples != planned) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Manifest manifest = parse_manifest(text, "fuzz.json");
    const Plan plan = plan_from_json(manifest.plan_json, "fuzz.json");
    check_plan(plan, manifest.plan_json);
  } catch (const smplsynth::Error&) {
    // Refusing bad input is the expected outcome for most inputs.
  }
  return 0;
}
