#include "core/collision/sat.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/geometry/vectorised.h"

namespace pilesafe {
namespace {

// The axis of least overlap found so far. Overlaps are negative on separating axes.
struct Best {
  double overlap = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // unit, from a towards b
  SatAxisKind kind = SatAxisKind::kFaceOfA;
  size_t index = std::numeric_limits<size_t>::max();  // of the axis in the order visited
};

// The loops over many axes below are vectorised (PILESAFE_VECTORISED), over columns padded to
// a multiple of kLanes. Only bounds and the Gauss-map test run in them; every exact projection
// is the scalar one.
constexpr size_t kLanes = EdgeFamilyColumns::kPadding;
constexpr double kParallelTolerance2 = ConvexPolyhedron::kParallelTolerance * ConvexPolyhedron::kParallelTolerance;

// Columns of doubles whose length only grows, so that refilling them costs no allocation
// and no zeroing.
struct Column {
  std::vector<double> values;
  double* Reserve(size_t n) {
    if (values.size() < n) values.resize(n);
    return values.data();
  }
};

// EdgeFamily::MayPairWith's test of one arc: s1 = v·h1 and s2 = v·h2.
inline std::uint64_t OnArc(double s1, double s2) {
  constexpr double kSlack = 1e-9;  // MayPairWith's
  return static_cast<std::uint64_t>(((s1 >= -kSlack) & (s2 >= -kSlack)) | ((s1 <= kSlack) & (s2 <= kSlack)));
}

// For family f of a (direction u, with kArcsF arcs) and every family g of b (at most kSlotsB
// arcs each): keep[g] = 1 when both families' arcs accept the axis u × v_g
// (EdgeFamily::MayPairWith both ways) and they are not parallel. One loop over g, unrolled
// over the arcs; only the few axes kept are formed (AddEdgeAxes).
template <size_t kArcsF, size_t kSlotsB>
[[gnu::always_inline]] inline void EdgeAxisRowOf(const EdgeFamilyColumns& a, size_t f, const EdgeFamilyColumns& b,
                                                 std::uint64_t* __restrict keep) {
  const size_t n = b.padded, stride_a = a.padded;
  const double ux = a.x[f], uy = a.y[f], uz = a.z[f];
  std::array<std::array<double, 6>, kArcsF> h_f;  // h1, h2 of f's arcs
  for (size_t k = 0; k < kArcsF; ++k) {
    const size_t i = k * stride_a + f;
    h_f[k] = {a.h1x[i], a.h1y[i], a.h1z[i], a.h2x[i], a.h2y[i], a.h2z[i]};
  }
  const double* __restrict x = b.x.data();
  const double* __restrict y = b.y.data();
  const double* __restrict z = b.z.data();
  const std::uint64_t* __restrict full_b = b.full_circle.data();
  const std::uint64_t* __restrict valid = b.valid.data();
  const double* __restrict h1x = b.h1x.data();
  const double* __restrict h1y = b.h1y.data();
  const double* __restrict h1z = b.h1z.data();
  const double* __restrict h2x = b.h2x.data();
  const double* __restrict h2y = b.h2y.data();
  const double* __restrict h2z = b.h2z.data();
  const std::uint64_t full_f = a.full_circle[f];
  for (size_t g = 0; g < n; ++g) {
    std::uint64_t by_f = full_f;  // f's arcs against v_g
    for (const auto& h : h_f) {
      by_f |= OnArc(x[g] * h[0] + y[g] * h[1] + z[g] * h[2], x[g] * h[3] + y[g] * h[4] + z[g] * h[5]);
    }
    std::uint64_t by_g = full_b[g];  // g's arcs against u
    for (size_t k = 0; k < kSlotsB; ++k) {
      const size_t i = k * n + g;
      by_g |= valid[i] & OnArc(ux * h1x[i] + uy * h1y[i] + uz * h1z[i], ux * h2x[i] + uy * h2y[i] + uz * h2z[i]);
    }
    const double cx = uy * z[g] - uz * y[g], cy = uz * x[g] - ux * z[g], cz = ux * y[g] - uy * x[g];
    keep[g] = by_f & by_g & static_cast<std::uint64_t>(cx * cx + cy * cy + cz * cz >= kParallelTolerance2);
  }
}

// EdgeAxisRowOf, for f's arc count and b's slots (each at most EdgeFamilyColumns::kMaxSlots).
PILESAFE_VECTORISED
void EdgeAxisRow(const EdgeFamilyColumns& a, size_t f, const EdgeFamilyColumns& b, std::uint64_t* __restrict keep) {
  size_t arcs_f = 0;
  while (arcs_f < a.slots && a.valid[arcs_f * a.padded + f] != 0) ++arcs_f;
  static_assert(EdgeFamilyColumns::kMaxSlots == 2, "the cases below");
  const auto row = [&]<size_t kArcsF, size_t kSlotsB>() { EdgeAxisRowOf<kArcsF, kSlotsB>(a, f, b, keep); };
  switch (3 * arcs_f + b.slots) {
    case 0: return row.template operator()<0, 0>();
    case 1: return row.template operator()<0, 1>();
    case 2: return row.template operator()<0, 2>();
    case 3: return row.template operator()<1, 0>();
    case 4: return row.template operator()<1, 1>();
    case 5: return row.template operator()<1, 2>();
    case 6: return row.template operator()<2, 0>();
    case 7: return row.template operator()<2, 1>();
    default: return row.template operator()<2, 2>();
  }
}

// The axes of one pair in columns, with lower bounds of their overlaps.
class AxisColumns {
 public:
  size_t size() const { return count_; }
  void Clear() { count_ = 0; }
  void Add(const std::vector<Eigen::Vector3d>& axes_W) {
    Reserve(count_ + axes_W.size());
    for (const auto& n_W : axes_W) {
      x_.values[count_] = n_W.x();
      y_.values[count_] = n_W.y();
      z_.values[count_] = n_W.z();
      ++count_;
    }
  }
  Eigen::Vector3d Axis(size_t i) const { return {x_.values[i], y_.values[i], z_.values[i]}; }
  double lower(size_t i) const { return lower_.values[i]; }

  // Appends the unit axis u × v of each pair of edge families of a and b (u of a, v of b, in
  // the order of a's families, then of b's) that may be a normal of the Minkowski difference:
  // their edges' arcs on the Gauss map cross (EdgeFamily::MayPairWith both ways), and they
  // are not parallel. These are the only edge-edge axes that can give the minimum. (A family of
  // more arcs than EdgeFamilyColumns::kMaxSlots pairs with every family: more axes, the same
  // answer.)
  void AddEdgeAxes(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
    thread_local std::vector<std::uint64_t> keep;
    thread_local std::vector<size_t> accepted;
    const EdgeFamilyColumns& families_a = a.edge_family_columns();
    const EdgeFamilyColumns& families_b = b.edge_family_columns();
    const size_t na = families_a.count, nb = families_b.count, stride_b = families_b.padded;
    const size_t begin = count_;
    Reserve(count_ + na * nb);
    keep.resize(stride_b);
    accepted.resize(stride_b);
    for (size_t f = 0; f < na; ++f) {
      EdgeAxisRow(families_a, f, families_b, keep.data());
      const double ux = families_a.x[f], uy = families_a.y[f], uz = families_a.z[f];
      // The accepted g, without a branch to mispredict: each index is written, and kept
      // when accepted.
      size_t kept = 0;
      for (size_t g = 0; g < nb; ++g) {
        accepted[kept] = g;
        kept += keep[g];
      }
      for (size_t i = 0; i < kept; ++i) {
        const size_t g = accepted[i];
        const double vx = families_b.x[g], vy = families_b.y[g], vz = families_b.z[g];
        const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
        x_.values[count_] = cx;
        y_.values[count_] = cy;
        z_.values[count_] = cz;
        lower_.values[count_] = cx * cx + cy * cy + cz * cz;  // the squared length until Normalise
        ++count_;
      }
    }
    Normalise(x_.values.data() + begin, y_.values.data() + begin, z_.values.data() + begin,
              lower_.values.data() + begin, count_ - begin);
  }

  // Bounds the overlap of the axes from `begin` on, in blocks: false at the first block with an
  // axis whose upper bound is ≤ stop_at (a separating axis). Otherwise keeps each lower bound
  // and moves `first` to the axis of the least one.
  bool Bound(const ConvexPolyhedron& a, const ConvexPolyhedron& b, size_t begin, double stop_at, size_t* first) {
    constexpr size_t kBlock = 4 * kLanes;  // separated pairs stop early; longer loops vectorise better
    double* columns[8];
    for (int k = 0; k < 8; ++k) columns[k] = bounds_[k].Reserve(count_);
    double* lower = lower_.Reserve(count_);
    for (size_t start = begin; start < count_; start += kBlock) {
      const size_t count = std::min(kBlock, count_ - start);
      const auto bounds = [&](int k) {
        return ConvexPolyhedron::BoundColumns{columns[k] + start, columns[k + 1] + start, columns[k + 2] + start,
                                              columns[k + 3] + start};
      };
      const double* x = x_.values.data() + start;
      const double* y = y_.values.data() + start;
      const double* z = z_.values.data() + start;
      a.BoundProjections(x, y, z, count, bounds(0));
      b.BoundProjections(x, y, z, count, bounds(4));
      if (!Overlaps(columns, start, count, stop_at, lower)) return false;
      for (size_t i = start; i < start + count; ++i) {
        if (lower[i] < lower[*first]) *first = i;
      }
    }
    return true;
  }

 private:
  void Reserve(size_t n) {
    x_.Reserve(n);
    y_.Reserve(n);
    z_.Reserve(n);
    lower_.Reserve(n);
  }

  PILESAFE_VECTORISED
  static void Normalise(double* __restrict x, double* __restrict y, double* __restrict z,
                        const double* __restrict length2, size_t count) {
    for (size_t i = 0; i < count; ++i) {
      const double length = std::sqrt(length2[i]);
      x[i] /= length;
      y[i] /= length;
      z[i] /= length;
    }
  }

  // Lower bounds of the overlaps from the inner intervals of a (columns 0–1: centre, reach)
  // and b (4–5); false when an upper one from the outer intervals (2–3, 6–7) is ≤ stop_at. The
  // overlap of c_a ± r_a and c_b ± r_b is r_a + r_b − |c_a − c_b|.
  PILESAFE_VECTORISED
  static bool Overlaps(double* const* columns, size_t start, size_t count, double stop_at, double* __restrict lower) {
    bool separated = false;
    for (size_t i = start; i < start + count; ++i) {
      const double upper = columns[3][i] + columns[7][i] - std::abs(columns[2][i] - columns[6][i]);
      separated |= upper <= stop_at;
      lower[i] = columns[1][i] + columns[5][i] - std::abs(columns[0][i] - columns[4][i]);
    }
    return !separated;
  }

  size_t count_ = 0;
  Column x_, y_, z_;  // unit axes
  Column lower_;      // of each bounded axis' overlap
  // Scratch of ConvexPolyhedron::BoundProjections: inner centre and reach, outer centre and
  // reach, of a then of b.
  std::array<Column, 8> bounds_;
};

// Projects a fundamental axis exactly: keeps it in `best` when its overlap is less (or equal
// and `index` earlier); false when it separates (overlap ≤ stop_at).
bool TestAxis(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Eigen::Vector3d& axis_W, SatAxisKind kind,
              size_t index, double stop_at, Best* best) {
  const Interval ia = a.Project(axis_W);
  const Interval ib = b.Project(axis_W);
  const double slide_down = ia.max - ib.min;  // move a by −slide_down · axis: a below b
  const double slide_up = ib.max - ia.min;    // move a by +slide_up · axis: a above b
  const double overlap = std::min(slide_down, slide_up);
  if (overlap < best->overlap || (overlap == best->overlap && index < best->index)) {
    best->overlap = overlap;
    best->n_W = slide_down < slide_up ? axis_W : Eigen::Vector3d(-axis_W);
    best->kind = kind;
    best->index = index;
  }
  return overlap > stop_at;
}

// VisitAxes for shapes whose bounds would cost what exact projections do: every axis
// projected, in order.
bool VisitEveryAxis(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double stop_at,
                    const std::vector<Eigen::Vector3d>* edge_axes, Best* best) {
  size_t index = 0;
  for (const auto& n_W : a.unique_face_normals()) {
    if (!TestAxis(a, b, n_W, SatAxisKind::kFaceOfA, index++, stop_at, best)) return false;
  }
  for (const auto& n_W : b.unique_face_normals()) {
    if (!TestAxis(a, b, n_W, SatAxisKind::kFaceOfB, index++, stop_at, best)) return false;
  }
  const auto test = [&](const Eigen::Vector3d& axis_W) {
    return TestAxis(a, b, axis_W, SatAxisKind::kEdgeEdge, index++, stop_at, best);
  };
  if (edge_axes != nullptr) return std::all_of(edge_axes->begin(), edge_axes->end(), test);
  thread_local AxisColumns axes;
  axes.Clear();
  axes.AddEdgeAxes(a, b);
  for (size_t i = 0; i < axes.size(); ++i) {
    if (!test(axes.Axis(i))) return false;
  }
  return true;
}

// VisitAxes for two boxes: their 15 axes from the rotation between the two frames, computed
// once (the OBB test of Gottschalk, Lin and Manocha, 1996), in VisitEveryAxis' order. The
// overlap is exact: only its rounding differs from projecting each axis. Each axis' direction
// is formed only when it becomes the best.
bool VisitBoxAxes(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double stop_at, Best* best) {
  const internal::BoxSupport& box_a = *a.box();
  const internal::BoxSupport& box_b = *b.box();
  const Eigen::Vector3d& h_a = box_a.half_size;
  const Eigen::Vector3d& h_b = box_b.half_size;
  const Eigen::Vector3d d_W = b.box_center() - a.box_center();
  const Eigen::Matrix3d C = box_a.R_WB.transpose() * box_b.R_WB;  // B's axes in A's frame
  const Eigen::Matrix3d C_abs = C.cwiseAbs();
  const Eigen::Vector3d d_A = box_a.R_WB.transpose() * d_W;
  const Eigen::Vector3d d_B = box_b.R_WB.transpose() * d_W;
  size_t index = 0;
  // Keeps an axis whose overlap is less than the best; false when it separates.
  const auto keep = [&](double overlap, SatAxisKind kind, const auto& axis_W) {
    if (overlap < best->overlap) {
      const Eigen::Vector3d n_W = axis_W();
      best->overlap = overlap;
      best->n_W = n_W.dot(d_W) > 0.0 ? n_W : Eigen::Vector3d(-n_W);
      best->kind = kind;
      best->index = index;
    }
    ++index;
    return overlap > stop_at;
  };
  for (int m = 0; m < 3; ++m) {
    const int i = box_a.normal_column[m];
    const double overlap = h_a[i] + C_abs.row(i).dot(h_b) - std::abs(d_A[i]);
    if (!keep(overlap, SatAxisKind::kFaceOfA, [&] { return a.unique_face_normals()[m]; })) return false;
  }
  for (int m = 0; m < 3; ++m) {
    const int j = box_b.normal_column[m];
    const double overlap = C_abs.col(j).dot(h_a) + h_b[j] - std::abs(d_B[j]);
    if (!keep(overlap, SatAxisKind::kFaceOfB, [&] { return b.unique_face_normals()[m]; })) return false;
  }
  // Axis A_i × B_j in A's frame: e_i × C.col(j).
  for (int f = 0; f < 3; ++f) {
    const int i = box_a.family_column[f], i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int g = 0; g < 3; ++g) {
      const int j = box_b.family_column[g], j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double length = std::sqrt(C(i1, j) * C(i1, j) + C(i2, j) * C(i2, j));
      if (length < ConvexPolyhedron::kParallelTolerance) continue;
      const double reach_a = h_a[i1] * C_abs(i2, j) + h_a[i2] * C_abs(i1, j);
      const double reach_b = h_b[j1] * C_abs(i, j2) + h_b[j2] * C_abs(i, j1);
      const double distance = std::abs(d_A[i2] * C(i1, j) - d_A[i1] * C(i2, j));
      const double overlap = (reach_a + reach_b - distance) / length;
      const auto axis_W = [&] {
        return Eigen::Vector3d(a.edge_families()[f].u_W.cross(b.edge_families()[g].u_W).normalized());
      };
      if (!keep(overlap, SatAxisKind::kEdgeEdge, axis_W)) return false;
    }
  }
  return true;
}

// Visits every fundamental axis, keeping the least overlap (the first axis of the least, in
// the order: unique face normals of a, then of b, then edge-family pairs). Stops, returning
// false, at an axis whose overlap is ≤ stop_at (use −∞ to visit them all).
//
// Exact projections are the cost, so they are spent only where they can matter. A first pass
// bounds every axis' overlap from both sides with the cheap bounds of BoundProjection: an
// upper bound ≤ stop_at is a separating axis, and the search stops there (the face normals
// are bounded before the edge axes are formed). The exact pass then starts at the axis of the
// least lower bound and projects only the axes whose lower bound does not exceed the least
// overlap found. The others' overlap is larger than one already seen: they change nothing,
// and separate nothing when nothing separated. The result is the one of projecting every
// axis exactly.
bool VisitAxes(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double stop_at,
               const std::vector<Eigen::Vector3d>* edge_axes, Best* best) {
  if (a.box() != nullptr && b.box() != nullptr) return VisitBoxAxes(a, b, stop_at, best);
  if (!a.has_round_bounds() && !b.has_round_bounds()) return VisitEveryAxis(a, b, stop_at, edge_axes, best);
  thread_local AxisColumns axes;
  axes.Clear();
  axes.Add(a.unique_face_normals());
  axes.Add(b.unique_face_normals());
  const size_t faces_of_a = a.unique_face_normals().size(), faces = axes.size();
  const auto kind_of = [&](size_t i) {
    return i < faces_of_a ? SatAxisKind::kFaceOfA : i < faces ? SatAxisKind::kFaceOfB : SatAxisKind::kEdgeEdge;
  };
  size_t first = 0;
  if (!axes.Bound(a, b, 0, stop_at, &first)) return false;
  if (edge_axes == nullptr) {
    axes.AddEdgeAxes(a, b);
  } else {
    axes.Add(*edge_axes);
  }
  if (!axes.Bound(a, b, faces, stop_at, &first)) return false;
  if (axes.size() == 0) return true;
  const auto test = [&](size_t i) { return TestAxis(a, b, axes.Axis(i), kind_of(i), i, stop_at, best); };
  if (!test(first)) return false;
  for (size_t i = 0; i < axes.size(); ++i) {
    // 1e-12 m: the bounds' rounding, which may differ from Project's.
    if (i == first || axes.lower(i) > best->overlap + 1e-12) continue;
    if (!test(i)) return false;
  }
  return true;
}

std::optional<Penetration> Penetrate(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance,
                                     const std::vector<Eigen::Vector3d>* edge_axes) {
  if (!a.bounding_box().intersects(b.bounding_box())) return std::nullopt;
  Best best;
  if (!VisitAxes(a, b, tolerance, edge_axes, &best)) return std::nullopt;
  // n points from a towards b: a leaves b by moving against it.
  return Penetration{best.overlap, -best.overlap * best.n_W, best.n_W, best.kind};
}

Separation Separate(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                    const std::vector<Eigen::Vector3d>* edge_axes) {
  Best best;
  VisitAxes(a, b, -std::numeric_limits<double>::infinity(), edge_axes, &best);
  return Separation{-best.overlap, best.n_W, best.kind};
}

}  // namespace

std::vector<Eigen::Vector3d> EdgeAxes(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  thread_local AxisColumns columns;
  columns.Clear();
  columns.AddEdgeAxes(a, b);
  std::vector<Eigen::Vector3d> axes(columns.size());
  for (size_t i = 0; i < axes.size(); ++i) axes[i] = columns.Axis(i);
  return axes;
}

std::optional<Penetration> CalcPenetration(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance) {
  return Penetrate(a, b, tolerance, nullptr);
}

std::optional<Penetration> CalcPenetration(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance,
                                           const std::vector<Eigen::Vector3d>& edge_axes) {
  return Penetrate(a, b, tolerance, &edge_axes);
}

Separation CalcSeparation(const ConvexPolyhedron& a, const ConvexPolyhedron& b) { return Separate(a, b, nullptr); }

Separation CalcSeparation(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                          const std::vector<Eigen::Vector3d>& edge_axes) {
  return Separate(a, b, &edge_axes);
}

}  // namespace pilesafe
