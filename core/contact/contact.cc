#include "core/contact/contact.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include "core/collision/broad_phase.h"
#include "core/collision/sat.h"
#include "core/common/demand.h"

namespace pilesafe {
namespace {

using Point2 = Eigen::Vector2d;

// Below this, lengths in the plane (metres) count as zero.
constexpr double kPlanarEpsilon = 1e-9;

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Convex hull, counter-clockwise, collinear points dropped (Andrew's monotone chain).
std::vector<Point2> Hull2(std::vector<Point2> points) {
  std::sort(points.begin(), points.end(),
            [](const Point2& p, const Point2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); });
  if (points.size() < 3) return points;
  std::vector<Point2> hull(2 * points.size());
  size_t k = 0;
  // Pops the last hull point while it is not a left turn by more than kPlanarEpsilon.
  const auto not_left = [&](const Point2& p) {
    return Cross(hull[k - 2], hull[k - 1], p) <= kPlanarEpsilon * (p - hull[k - 2]).norm();
  };
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && not_left(points[i])) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && not_left(points[i])) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// A feature in the plane: a point, a segment or a convex polygon (counter-clockwise).
std::vector<Point2> Feature(const std::vector<Point2>& points) {
  std::vector<Point2> distinct;
  for (const auto& p : points) {
    if (std::none_of(distinct.begin(), distinct.end(),
                     [&](const Point2& q) { return (p - q).norm() <= kPlanarEpsilon; })) {
      distinct.push_back(p);
    }
  }
  std::vector<Point2> hull = Hull2(distinct);
  if (hull.size() < 3) return hull;
  // A polygon thinner than kPlanarEpsilon is a segment between its two farthest points.
  size_t i0 = 0, i1 = 1;
  for (size_t i = 0; i < hull.size(); ++i) {
    for (size_t j = i + 1; j < hull.size(); ++j) {
      if ((hull[i] - hull[j]).norm() > (hull[i0] - hull[i1]).norm()) std::tie(i0, i1) = std::pair(i, j);
    }
  }
  const double length = (hull[i1] - hull[i0]).norm();
  for (const auto& p : hull) {
    if (std::abs(Cross(hull[i0], hull[i1], p)) > kPlanarEpsilon * length) return hull;
  }
  return {hull[i0], hull[i1]};
}

// Sutherland–Hodgman: `subject` clipped by the convex, counter-clockwise `clip`, with the
// slack of Inside: two faces that share an edge meet along it however their coordinates round.
std::vector<Point2> ClipPolygon(std::vector<Point2> subject, const std::vector<Point2>& clip) {
  for (size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const Point2& p = clip[i];
    const Point2& q = clip[(i + 1) % clip.size()];
    const double slack = kPlanarEpsilon * (q - p).norm();
    std::vector<Point2> out;
    for (size_t j = 0; j < subject.size(); ++j) {
      const Point2& s = subject[j];
      const Point2& e = subject[(j + 1) % subject.size()];
      const double ds = Cross(p, q, s), de = Cross(p, q, e);
      const bool s_in = ds >= -slack, e_in = de >= -slack;
      if (s_in) out.push_back(s);
      if (s_in != e_in) out.push_back(s + (e - s) * std::clamp(ds / (ds - de), 0.0, 1.0));
    }
    subject = std::move(out);
  }
  return subject;
}

// The part of segment [s, e] inside the convex, counter-clockwise `polygon` (Cyrus–Beck),
// with the slack of Inside: a segment along an edge of the polygon, as two edges side by side
// give, lies inside however the last bit of its coordinates rounds.
std::vector<Point2> ClipSegment(const Point2& s, const Point2& e, const std::vector<Point2>& polygon) {
  double t0 = 0.0, t1 = 1.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Point2& p = polygon[i];
    const Point2& q = polygon[(i + 1) % polygon.size()];
    // Inside is Cross(p, q, x) ≥ −kPlanarEpsilon·|pq|; Cross is linear in t along the segment.
    const double slack = kPlanarEpsilon * (q - p).norm();
    const double c0 = Cross(p, q, s), c1 = Cross(p, q, e);
    const bool s_in = c0 >= -slack, e_in = c1 >= -slack;
    if (!s_in && !e_in) return {};
    if (!s_in) t0 = std::max(t0, c0 / (c0 - c1));
    if (!e_in) t1 = std::min(t1, c0 / (c0 - c1));
    if (t0 > t1) return {};
  }
  return {s + (e - s) * t0, s + (e - s) * t1};
}

bool Inside(const Point2& x, const std::vector<Point2>& polygon) {
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Point2 edge = polygon[(i + 1) % polygon.size()] - polygon[i];
    if (Cross(polygon[i], polygon[(i + 1) % polygon.size()], x) < -kPlanarEpsilon * edge.norm()) {
      return false;
    }
  }
  return true;
}

// Two segments: their crossing point, or the overlap of two collinear ones.
std::vector<Point2> IntersectSegments(const Point2& p0, const Point2& p1, const Point2& q0, const Point2& q1) {
  const Point2 r = p1 - p0, s = q1 - q0;
  const double denom = r.x() * s.y() - r.y() * s.x();
  const double scale = r.norm() * s.norm();
  if (std::abs(denom) > 1e-12 * scale) {
    const Point2 d = q0 - p0;
    const double t = (d.x() * s.y() - d.y() * s.x()) / denom;
    const double u = (d.x() * r.y() - d.y() * r.x()) / denom;
    const double slack_t = kPlanarEpsilon / r.norm(), slack_u = kPlanarEpsilon / s.norm();
    if (t < -slack_t || t > 1 + slack_t || u < -slack_u || u > 1 + slack_u) return {};
    return {p0 + r * std::clamp(t, 0.0, 1.0)};
  }
  // Parallel: side by side on one line?
  const Point2 dir = r.normalized();
  const Point2 offset = q0 - p0;
  if (std::abs(dir.x() * offset.y() - dir.y() * offset.x()) > kPlanarEpsilon) return {};
  const double lo = std::max(0.0, std::min(dir.dot(q0 - p0), dir.dot(q1 - p0)));
  const double hi = std::min(r.norm(), std::max(dir.dot(q0 - p0), dir.dot(q1 - p0)));
  if (hi - lo <= kPlanarEpsilon) return {};
  return {p0 + dir * lo, p0 + dir * hi};
}

// Intersection of two features; empty when they meet only in a vertex (dropped).
std::vector<Point2> Intersect(const std::vector<Point2>& f, const std::vector<Point2>& g) {
  if (f.size() < g.size()) return Intersect(g, f);
  if (g.size() == 1) {
    // Vertex on face: a point. Vertex on vertex or on edge: unstable, dropped.
    if (f.size() >= 3 && Inside(g[0], f)) return g;
    return {};
  }
  if (g.size() == 2) {
    if (f.size() >= 3) return ClipSegment(g[0], g[1], f);
    return IntersectSegments(f[0], f[1], g[0], g[1]);
  }
  return ClipPolygon(f, g);
}

// An edge of `body` on the line through p and q (within `tolerance`), if there is one.
std::optional<ConvexPolyhedron::Edge> EdgeAlong(const ConvexPolyhedron& body, const Eigen::Vector3d& p,
                                                const Eigen::Vector3d& q, double tolerance) {
  const Eigen::Vector3d d = (q - p).normalized();
  const auto off_line = [&](const Eigen::Vector3d& x) { return ((x - p) - (x - p).dot(d) * d).norm(); };
  for (const auto& edge : body.edges()) {
    const Eigen::Vector3d& u = body.vertices()[edge.tail];
    const Eigen::Vector3d& v = body.vertices()[edge.head];
    if (std::abs((v - u).normalized().dot(d)) < 1.0 - 1e-9) continue;
    if (off_line(u) <= tolerance && off_line(v) <= tolerance) return edge;
  }
  return std::nullopt;
}

// Two parallel edges side by side (each alone, or the rim of a face) admit every plane
// through their common line whose normal lies between the normals of each edge's two
// faces: the SAT axis of least overlap is only the end of that range that one face gives
// (often zero overlap on several axes). The middle of the range is the plane that neither
// edge's faces favour: two barrels bulge to bulge touch on a vertical plane, not on one
// tilted like a face of either.
// `n` (from a towards b) is the SAT normal; the result lies in the same plane normal to the
// edges, or is `n` when the ranges do not overlap.
Eigen::Vector3d EdgeOnEdgeNormal(const ConvexPolyhedron& a, const ConvexPolyhedron::Edge& edge_a,
                                 const ConvexPolyhedron& b, const ConvexPolyhedron::Edge& edge_b,
                                 const Eigen::Vector3d& n) {
  const Eigen::Vector3d d = (a.vertices()[edge_a.head] - a.vertices()[edge_a.tail]).normalized();
  const Eigen::Vector3d e1 = (n - n.dot(d) * d).normalized();
  const Eigen::Vector3d e2 = d.cross(e1);
  const auto angle = [&](const Eigen::Vector3d& v) { return std::atan2(v.dot(e2), v.dot(e1)); };
  // The range of each edge, as angles about d from n: a's face normals, and b's negated.
  const double a1 = angle(a.faces()[edge_a.left_face].n_W), a2 = angle(a.faces()[edge_a.right_face].n_W);
  const double b1 = angle(-b.faces()[edge_b.left_face].n_W), b2 = angle(-b.faces()[edge_b.right_face].n_W);
  const double lo = std::max(std::min(a1, a2), std::min(b1, b2));
  const double hi = std::min(std::max(a1, a2), std::max(b1, b2));
  if (lo > hi) return n;
  const double mid = (lo + hi) / 2.0;
  return std::cos(mid) * e1 + std::sin(mid) * e2;
}

}  // namespace

const char* ContactTypeName(ContactType type) {
  switch (type) {
    case ContactType::kPolygon: return "polygon";
    case ContactType::kSegment: return "segment";
    case ContactType::kPoint: return "point";
  }
  return "?";
}

std::optional<Contact> FindContact(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance) {
  PILESAFE_DEMAND(tolerance > 0.0, "the contact tolerance is positive");
  const Separation separation = CalcSeparation(a, b);
  if (std::abs(separation.signed_distance) > tolerance) return std::nullopt;
  const Eigen::Vector3d& n = separation.n_W;

  // The plane midway between a's extreme along n and b's extreme against it.
  const double top_a = a.Project(n).max;
  const double bottom_b = b.Project(n).min;
  const double offset = (top_a + bottom_b) / 2.0;

  // An orthonormal basis (t1, t2, n).
  const Eigen::Vector3d t1 =
      (std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const auto in_plane = [&](const Eigen::Vector3d& v) { return Point2(t1.dot(v), t2.dot(v)); };

  std::vector<Point2> near_a, near_b;
  for (const auto& v : a.vertices()) {
    if (n.dot(v) >= top_a - tolerance) near_a.push_back(in_plane(v));
  }
  for (const auto& v : b.vertices()) {
    if (n.dot(v) <= bottom_b + tolerance) near_b.push_back(in_plane(v));
  }
  const std::vector<Point2> feature_a = Feature(near_a), feature_b = Feature(near_b);
  const std::vector<Point2> set = Feature(Intersect(feature_a, feature_b));
  if (set.empty()) return std::nullopt;
  // A single point is a contact only as vertex on face or edge across edge; two faces, or
  // an edge and a face, that meet in one point meet corner to corner: dropped as unstable.
  const size_t smaller = std::min(feature_a.size(), feature_b.size());
  const size_t larger = std::max(feature_a.size(), feature_b.size());
  if (set.size() == 1 && smaller >= 2 && larger >= 3) return std::nullopt;

  Contact contact;
  contact.a = 0;
  contact.b = 1;
  contact.type = set.size() >= 3   ? ContactType::kPolygon
                 : set.size() == 2 ? ContactType::kSegment
                                   : ContactType::kPoint;
  for (const auto& p : set) contact.points_W.push_back(p.x() * t1 + p.y() * t2 + offset * n);
  contact.n_W = n;
  if (contact.type == ContactType::kSegment) {
    const Eigen::Vector3d &p0 = contact.points_W[0], &p1 = contact.points_W[1];
    const auto edge_a = EdgeAlong(a, p0, p1, tolerance), edge_b = EdgeAlong(b, p0, p1, tolerance);
    if (edge_a && edge_b) contact.n_W = EdgeOnEdgeNormal(a, *edge_a, b, *edge_b, n);
  }
  contact.signed_distance = separation.signed_distance;
  return contact;
}

std::vector<Contact> FindContacts(const Bodies& bodies, double tolerance) {
  const std::vector<ConvexPolyhedron>& polyhedra = bodies.polyhedra();
  const std::vector<bool>& is_static = bodies.is_static();
  std::vector<Contact> contacts;
  for (const auto& [i, j] : FindNearbyPairs(polyhedra, tolerance / 2.0)) {
    if (is_static[i] && is_static[j]) continue;
    if (auto contact = FindContact(polyhedra[i], polyhedra[j], tolerance)) {
      contact->a = i;
      contact->b = j;
      contacts.push_back(std::move(*contact));
    }
  }
  return contacts;
}

}  // namespace pilesafe
