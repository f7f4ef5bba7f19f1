// The one validator of plans, shared by make_plan (plan_request.cpp) and plan_from_json
// (plan_json.cpp).
#pragma once

#include <string_view>

#include "smplsynth/dataset/plan.hpp"

namespace smplsynth::dataset {

// What every plan must satisfy before anything is drawn or written from it. `where` names its
// origin: "" for a request's plan, whose errors are RequestErrors naming the field; a manifest's
// path for a recorded one, whose errors name it and the key ("m.json: plan: shard_size: ...").
void check_plan(const Plan& plan, std::string_view where);

}  // namespace smplsynth::dataset
