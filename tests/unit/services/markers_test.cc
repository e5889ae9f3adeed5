// The decision drawn as RViz2 markers: what each object, relation and the choice become.
#include "services/common/markers.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/io/scene_io.h"

namespace pilesafe::services {
namespace {

using visualization_msgs::msg::Marker;
namespace kind = visualization_msgs::msg::Marker_Constants;

const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;

struct Drawn {
  SupportGraph graph;
  CandidateRanking ranking;
  visualization_msgs::msg::MarkerArray markers;

  explicit Drawn(const Scene& scene) {
    graph = RunSupportStage(scene, "test");
    ranking = RunDecisionStage(graph);
    std_msgs::msg::Header header;
    header.frame_id("world");
    markers = ToMarkersMsg(graph, ranking, header);
  }
  std::vector<Marker> In(const std::string& ns) const {
    std::vector<Marker> out;
    for (const auto& m : markers.markers()) {
      if (m.ns() == ns) out.push_back(m);
    }
    return out;
  }
  const Marker& Shape(const std::string& id) const {
    const int i = static_cast<int>(std::find(graph.ids.begin(), graph.ids.end(), id) - graph.ids.begin());
    for (const auto& m : markers.markers()) {
      if ((m.ns() == kObjectsNs || m.ns() == kContainerNs) && m.id() == i) return m;
    }
    throw std::runtime_error("no marker for " + id);
  }
};

TEST(MarkersTest, AStackIsDrawnShapeForShapeWithItsSupportAndTheChoice) {
  const Scene scene = ReadScene(kData / "stack_of_three.json");
  const Drawn d(scene);
  ASSERT_EQ(d.ranking.status, StageStatus::kOk);
  const auto& all = d.markers.markers();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front().action(), kind::DELETEALL) << "the decision before is cleared first";
  for (const auto& m : all) EXPECT_EQ(m.header().frame_id(), "world");

  ASSERT_EQ(d.In(kObjectsNs).size(), 3u);
  EXPECT_EQ(d.In(kContainerNs).size(), 1u) << "the floor";
  EXPECT_EQ(d.In(kLabelsNs).size(), 3u);
  for (const auto& object : scene.objects) {
    SCOPED_TRACE(object.id);
    const Marker& m = d.Shape(object.id);
    EXPECT_EQ(m.type(), kind::CUBE);
    const auto& size = std::get<Box>(object.shape).size;
    EXPECT_DOUBLE_EQ(m.scale().x(), size.x());
    EXPECT_DOUBLE_EQ(m.scale().z(), size.z());
    EXPECT_DOUBLE_EQ(m.pose().position().z(), object.pose.p_WB.z());
  }
  EXPECT_GT(d.Shape("top").color().g(), 0.9f) << "safe: green";
  EXPECT_GT(d.Shape("bottom").color().r(), 0.9f) << "moves two others: red";

  // One arrow per direct relation, from the supporter's centre to the supported one's.
  const auto arrows = d.In(kSupportNs);
  const auto direct = std::count_if(d.graph.supp.begin(), d.graph.supp.end(), [](auto& r) { return r.direct; });
  ASSERT_EQ(static_cast<long>(arrows.size()), direct);
  ASSERT_EQ(direct, 2);
  for (const auto& a : arrows) {
    ASSERT_EQ(a.points().size(), 2u);
    EXPECT_LT(a.points()[0].z(), a.points()[1].z()) << "the supporter is below";
  }
  const auto chosen = d.In(kChosenNs);
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[1].text(), "remove top");
  ASSERT_EQ(d.In(kStatusNs).size(), 1u);
  EXPECT_EQ(d.In(kStatusNs)[0].text(), "OK");
}

TEST(MarkersTest, CylindersAreCylindersAndOtherShapesTheirHullsTriangles) {
  Scene scene = ReadScene(kData / "stack_of_three.json");
  scene.objects[1].shape = Cylinder{0.3, 0.4, 36};
  scene.objects[3].shape = Convex{{{-0.2, -0.2, -0.1}, {0.2, -0.2, -0.1}, {0, 0.2, -0.1}, {0, 0, 0.1}}};
  std_msgs::msg::Header header;
  const auto markers = ToMarkersMsg({.ids = {"floor", "c", "b", "x"}, .objects = scene.objects}, {}, header);
  std::vector<Marker> shapes;
  for (const auto& m : markers.markers()) {
    if (m.ns() == kObjectsNs) shapes.push_back(m);
  }
  ASSERT_EQ(shapes.size(), 3u);
  EXPECT_EQ(shapes[0].type(), kind::CYLINDER);
  EXPECT_DOUBLE_EQ(shapes[0].scale().x(), 0.6) << "a diameter";
  EXPECT_DOUBLE_EQ(shapes[0].scale().z(), 0.4);
  EXPECT_EQ(shapes[2].type(), kind::TRIANGLE_LIST);
  EXPECT_EQ(shapes[2].points().size(), 4u * 3) << "a tetrahedron: four triangles, in the world frame";
  EXPECT_NEAR(shapes[2].points()[0].z(), scene.objects[3].pose.p_WB.z(), 0.11);
}

TEST(MarkersTest, AnUnexplainedObjectIsMagentaAndSaysSo) {
  Scene scene = ReadScene(kData / "stack_of_three.json");
  auto& top = scene.objects[*scene.FindObject("top")];
  top.pose.p_WB.x() += 0.75 * std::get<Box>(top.shape).size.x();  // overhangs: cannot rest
  const Drawn d(scene);
  ASSERT_EQ(d.graph.unexplained.size(), 1u);
  const Marker& m = d.Shape("top");
  EXPECT_GT(m.color().r(), 0.8f);
  EXPECT_GT(m.color().b(), 0.8f);
  EXPECT_LT(m.color().g(), 0.1f);
  const auto labels = d.In(kLabelsNs);
  EXPECT_TRUE(std::any_of(labels.begin(), labels.end(), [](const Marker& l) { return l.text() == "top unexplained"; }));
}

TEST(MarkersTest, AWithdrawnRankingClearsTheDrawingAndSaysWhy) {
  std_msgs::msg::Header header;
  const auto markers = ToMarkersMsg({}, {.status = StageStatus::kStale, .reason = "scan 4: removed \"top\""}, header);
  ASSERT_EQ(markers.markers().size(), 2u);
  EXPECT_EQ(markers.markers()[0].action(), kind::DELETEALL);
  EXPECT_EQ(markers.markers()[1].text(), "STALE_INPUT: scan 4: removed \"top\"");
}

}  // namespace
}  // namespace pilesafe::services
