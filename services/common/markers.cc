#include "services/common/markers.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "core/common/demand.h"
#include "core/geometry/convex_polyhedron.h"
#include "services/common/convert.h"

namespace pilesafe::services {
namespace {

using visualization_msgs::msg::Marker;
namespace kind = visualization_msgs::msg::Marker_Constants;

std_msgs::msg::ColorRGBA Color(double r, double g, double b, double a) {
  std_msgs::msg::ColorRGBA c;
  c.r(static_cast<float>(r));
  c.g(static_cast<float>(g));
  c.b(static_cast<float>(b));
  c.a(static_cast<float>(a));
  return c;
}

// A marker of `ns` and `id` in the header's frame, identity pose, drawn until replaced.
Marker Make(const std_msgs::msg::Header& header, const char* ns, int id, int type) {
  Marker m;
  m.header(header);
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(kind::ADD);
  m.pose().orientation().w(1.0);
  m.scale(ToVector3(Eigen::Vector3d::Ones()));
  return m;
}

// The object's shape at its pose: a primitive where one fits, else the triangles of its hull
// (the object's polyhedron in the world frame).
void SetShape(const SceneObject& object, const ConvexPolyhedron& hull, Marker* m) {
  if (const auto* box = std::get_if<Box>(&object.shape)) {
    m->type(kind::CUBE);
    m->pose(ToPoseMsg(object.pose));
    m->scale(ToVector3(box->size));
  } else if (const auto* cylinder = std::get_if<Cylinder>(&object.shape)) {
    m->type(kind::CYLINDER);
    m->pose(ToPoseMsg(object.pose));
    m->scale(ToVector3({2 * cylinder->radius, 2 * cylinder->radius, cylinder->height}));
  } else if (const auto* barrel = std::get_if<Barrel>(&object.shape)) {
    m->type(kind::CYLINDER);
    m->pose(ToPoseMsg(object.pose));
    m->scale(ToVector3({2 * barrel->mid_radius, 2 * barrel->mid_radius, barrel->height}));
  } else {
    m->type(kind::TRIANGLE_LIST);  // world-frame points, identity pose
    for (const auto& face : hull.faces()) {
      for (size_t k = 1; k + 1 < face.loop.size(); ++k) {  // a fan over the face's loop
        for (int v : {face.loop[0], face.loop[k], face.loop[k + 1]}) {
          m->points().push_back(ToPoint(hull.vertices()[static_cast<size_t>(v)]));
        }
      }
    }
  }
}

// How far the hull reaches above the object's origin along world z, for what is drawn above it.
double HalfHeight(const SceneObject& object, const ConvexPolyhedron& hull) {
  double top = object.pose.p_WB.z();
  for (const auto& v : hull.vertices()) top = std::max(top, v.z());
  return top - object.pose.p_WB.z();
}

}  // namespace

visualization_msgs::msg::MarkerArray ToMarkersMsg(const SupportGraph& graph, const CandidateRanking& ranking,
                                                  const std_msgs::msg::Header& header) {
  PILESAFE_DEMAND(graph.objects.empty() || graph.objects.size() == graph.ids.size(), "one object per id");
  visualization_msgs::msg::MarkerArray out;
  auto& markers = out.markers();
  Marker clear = Make(header, "", 0, kind::CUBE);
  clear.action(kind::DELETEALL);
  markers.push_back(clear);

  const int n = static_cast<int>(graph.objects.size());
  const bool ranked = ranking.status == StageStatus::kOk || ranking.status == StageStatus::kNoSafeObject;
  std::vector<double> p_safe(static_cast<size_t>(n), 0.0);
  for (const auto& r : ranking.ranking) {
    if (r.object >= 0 && r.object < n) p_safe[static_cast<size_t>(r.object)] = r.p_safe;
  }
  const auto unexplained = [&](int i) {
    return std::find(graph.unexplained.begin(), graph.unexplained.end(), i) != graph.unexplained.end();
  };
  Eigen::Vector3d top = Eigen::Vector3d::Zero();  // above the highest object, for the status
  std::vector<double> halves(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const SceneObject& object = graph.objects[static_cast<size_t>(i)];
    const ConvexPolyhedron hull = ConvexPolyhedron::FromShape(object.shape, object.pose);
    const double half = halves[static_cast<size_t>(i)] = HalfHeight(object, hull);
    if (i == 0 || object.pose.p_WB.z() + half > top.z()) top = object.pose.p_WB + Eigen::Vector3d(0, 0, half);
    Marker shape = Make(header, object.is_static ? kContainerNs : kObjectsNs, i, kind::CUBE);
    SetShape(object, hull, &shape);
    const double p = p_safe[static_cast<size_t>(i)];
    shape.color(object.is_static ? Color(0.6, 0.6, 0.6, 0.15)
                : !ranked        ? Color(0.5, 0.5, 0.5, 0.9)
                : unexplained(i) ? Color(0.9, 0.0, 0.9, 0.9)
                                 : Color(1.0 - p, p, 0.1, 0.9));
    markers.push_back(shape);
    if (object.is_static) continue;
    Marker label = Make(header, kLabelsNs, i, kind::TEXT_VIEW_FACING);
    label.pose().position(ToPoint(object.pose.p_WB + Eigen::Vector3d(0, 0, half + 0.08)));
    label.scale(ToVector3({0.08, 0.08, 0.08}));  // text height, metres
    label.color(Color(1, 1, 1, 1));
    label.text(!ranked          ? object.id
               : unexplained(i) ? fmt::format("{} unexplained", object.id)
                                : fmt::format("{} {:.2f}", object.id, p));
    markers.push_back(label);
  }
  int arrow = 0;
  for (const auto& relation : graph.supp) {
    if (!relation.direct || relation.a >= n || relation.b >= n) continue;
    Marker m = Make(header, kSupportNs, arrow++, kind::ARROW);
    m.points().push_back(ToPoint(graph.objects[static_cast<size_t>(relation.a)].pose.p_WB));
    m.points().push_back(ToPoint(graph.objects[static_cast<size_t>(relation.b)].pose.p_WB));
    m.scale(ToVector3({0.02, 0.05, 0.06}));  // shaft diameter, head diameter, head length
    m.color(Color(0.2, 0.5, 1.0, std::clamp(relation.probability, 0.2, 1.0)));
    markers.push_back(m);
  }
  if (ranked && !ranking.ranking.empty() && ranking.ranking.front().object < n) {
    const auto c = static_cast<size_t>(ranking.ranking.front().object);
    const SceneObject& chosen = graph.objects[c];
    const Eigen::Vector3d above = chosen.pose.p_WB + Eigen::Vector3d(0, 0, halves[c]);
    Marker m = Make(header, kChosenNs, 0, kind::ARROW);
    m.points().push_back(ToPoint(above + Eigen::Vector3d(0, 0, 0.5)));
    m.points().push_back(ToPoint(above + Eigen::Vector3d(0, 0, 0.05)));
    m.scale(ToVector3({0.04, 0.1, 0.12}));
    m.color(Color(1.0, 0.85, 0.0, 1.0));
    markers.push_back(m);
    Marker name = Make(header, kChosenNs, 1, kind::TEXT_VIEW_FACING);
    name.pose().position(ToPoint(above + Eigen::Vector3d(0, 0, 0.6)));
    name.scale(ToVector3({0.12, 0.12, 0.12}));
    name.color(Color(1.0, 0.85, 0.0, 1.0));
    name.text("remove " + chosen.id);
    markers.push_back(name);
  }
  Marker status = Make(header, kStatusNs, 0, kind::TEXT_VIEW_FACING);
  status.pose().position(ToPoint(top + Eigen::Vector3d(0, 0, 1.0)));
  status.scale(ToVector3({0.12, 0.12, 0.12}));
  status.color(Color(1, 1, 1, 1));
  status.text(ranking.reason.empty() ? std::string(StageStatusName(ranking.status))
                                     : fmt::format("{}: {}", StageStatusName(ranking.status), ranking.reason));
  markers.push_back(status);
  return out;
}

}  // namespace pilesafe::services
