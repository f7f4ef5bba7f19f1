// check_html's 3D viewer section (smplsynth/transfer/check_report.hpp): the entries' data, which
// no label can break out of, and the scripts in the order viewer.js needs them; without the
// viewer's scripts, one line and no script at all. The page in a browser:
// tests/python/test_check_page.py.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/transfer/check_report.hpp"
#include "support/test_data.hpp"
#include "support/tiny_datasets.hpp"

namespace smplsynth::transfer {
namespace {

using smplsynth::testing::ScratchDir;

// A check of a tiny dataset's train split with the baselines alone (its rows' methods are gone
// with the function, and check_html runs none).
CheckReport baseline_report(const ScratchDir& dir) {
  smplsynth::testing::generate_tiny(smplsynth::testing::tiny_plan({.triplets = 3}), dir / "data");
  const dataset::DatasetSplit split = dataset::open_dataset_split(dir / "data", "train");
  const SkeletonTransfer skeleton(body::load_model(smplsynth::testing::data_path("tiny_model.npz")));
  CheckOptions options;
  options.details.reset();
  CheckReport report;
  report.dataset = "data";
  report.methods = standard_methods(CheckMethods{skeleton});
  report.splits.push_back(check_split(skeleton.model(), report.methods, split, options));
  return report;
}

std::vector<std::string> script_tags(const std::string& page) {
  std::vector<std::string> tags;
  for (std::size_t at = page.find("<script"); at != std::string::npos;
       at = page.find("<script", at + 1))
    tags.push_back(page.substr(at, page.find('>', at) + 1 - at));
  return tags;
}

TEST(CheckPage, TheViewersDataAndScripts) {
  ScratchDir dir;
  CheckReport report = baseline_report(dir);
  ViewerEntry entry;
  entry.label = "train: worst </script><b>sample 0";
  entry.script = "viewer/meshes/train-0.js";
  entry.files = {"viewer/meshes/train-0-identity.glb"};
  entry.panels = {{"identity", "identity", "#739ee6", ""}};
  entry.legend = "distance to the ground truth";
  entry.legend_high = 0.02;
  report.viewer = ReportViewer{{entry}, ""};
  const std::string page = check_html(report, std::nullopt);

  EXPECT_EQ(script_tags(page),
            (std::vector<std::string>{"<script type=\"application/json\" id=\"viewer-data\">",
                                      "<script async src=\"viewer/meshes/train-0.js\">",
                                      "<script defer src=\"viewer/three.min.js\">",
                                      "<script defer src=\"viewer/GLTFLoader.js\">",
                                      "<script defer src=\"viewer/OrbitControls.js\">",
                                      "<script defer src=\"viewer/viewer.js\">"}));
  const std::size_t data = page.find("id=\"viewer-data\">") + 17;
  const std::string json = page.substr(data, page.find("</script>", data) - data);
  EXPECT_EQ(json.find('<'), std::string::npos);  // the label's "</script>" is escaped
  const nlohmann::json parsed = nlohmann::json::parse(json);
  EXPECT_EQ(parsed["entries"][0]["label"], entry.label);
  EXPECT_EQ(parsed["entries"][0]["legend"]["high_mm"], 20.0);
  EXPECT_EQ(parsed["entries"][0]["panels"][0]["colour"], "#739ee6");
  EXPECT_NE(page.find("the prediction, of skeleton oracle (the data's own joints and weights), is"),
            std::string::npos);
}

TEST(CheckPage, WithoutTheViewersScriptsOneLineAndNoScript) {
  ScratchDir dir;
  CheckReport report = baseline_report(dir);
  EXPECT_EQ(check_html(report, std::nullopt).find("3D viewer"), std::string::npos);
  report.viewer = ReportViewer{{}, "three.js was not installed"};
  const std::string page = check_html(report, std::nullopt);
  EXPECT_NE(page.find("<h2 id=\"viewer\">3D viewer</h2>\n<p>three.js was not installed</p>"),
            std::string::npos);
  EXPECT_TRUE(script_tags(page).empty());
}

}  // namespace
}  // namespace smplsynth::transfer
