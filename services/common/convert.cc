#include "services/common/convert.h"

#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe::services {
namespace {

namespace msg = pilesafe_msgs::msg;

// geometry_msgs Point or Vector3 from a vector.
template <class Message>
Message ToXyz(const Eigen::Vector3d& v) {
  Message m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

}  // namespace

geometry_msgs::msg::Point ToPoint(const Eigen::Vector3d& p) { return ToXyz<geometry_msgs::msg::Point>(p); }
geometry_msgs::msg::Vector3 ToVector3(const Eigen::Vector3d& v) { return ToXyz<geometry_msgs::msg::Vector3>(v); }

geometry_msgs::msg::Pose ToPoseMsg(const Pose& X_WB) {
  geometry_msgs::msg::Pose out;
  out.position(ToPoint(X_WB.p_WB));
  out.orientation().x(X_WB.q_WB.x());
  out.orientation().y(X_WB.q_WB.y());
  out.orientation().z(X_WB.q_WB.z());
  out.orientation().w(X_WB.q_WB.w());
  return out;
}

namespace {

template <class V>
Eigen::Vector3d FromXyz(const V& v) {
  return {v.x(), v.y(), v.z()};
}

msg::Shape ToShapeMsg(const Shape& shape) {
  msg::Shape out;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          out.kind(msg::Shape_Constants::BOX);
          out.size(ToVector3(s.size));
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          out.kind(msg::Shape_Constants::CYLINDER);
          out.radius(s.radius);
          out.height(s.height);
          out.segments(static_cast<uint32_t>(s.segments));
        } else if constexpr (std::is_same_v<T, Barrel>) {
          out.kind(msg::Shape_Constants::BARREL);
          out.end_radius(s.end_radius);
          out.mid_radius(s.mid_radius);
          out.height(s.height);
          out.segments(static_cast<uint32_t>(s.segments));
        } else {
          out.kind(msg::Shape_Constants::CONVEX);
          for (const auto& v : s.vertices_B) out.vertices().push_back(ToPoint(v));
        }
      },
      shape);
  return out;
}

int Segments(uint32_t segments, const std::string& where) {
  if (segments == 0) return 36;
  if (segments > static_cast<uint32_t>(kMaxSegments)) {
    throw InputError(fmt::format("{}: {} segments, more than {}", where, segments, kMaxSegments));
  }
  return static_cast<int>(segments);
}

Shape FromShapeMsg(const msg::Shape& shape, const std::string& where) {
  switch (shape.kind()) {
    case msg::Shape_Constants::BOX: return Box{FromXyz(shape.size())};
    case msg::Shape_Constants::CYLINDER:
      return Cylinder{shape.radius(), shape.height(), Segments(shape.segments(), where)};
    case msg::Shape_Constants::BARREL:
      return Barrel{shape.end_radius(), shape.mid_radius(), shape.height(), Segments(shape.segments(), where)};
    case msg::Shape_Constants::CONVEX: {
      if (shape.vertices().size() > static_cast<size_t>(kMaxConvexVertices)) {
        throw InputError(
            fmt::format("{}: {} vertices, more than {}", where, shape.vertices().size(), kMaxConvexVertices));
      }
      Convex convex;
      for (const auto& v : shape.vertices()) convex.vertices_B.push_back(FromXyz(v));
      return convex;
    }
    default: break;
  }
  throw InputError(fmt::format("{}: unknown shape kind {}", where, static_cast<int>(shape.kind())));
}

// A pose as sent. Within ValidateScene's slack the quaternion is normalised, as the scene
// files do; beyond it, it is left for ValidateScene to reject with its reason.
Pose FromPoseMsg(const geometry_msgs::msg::Pose& pose) {
  Pose X_WB;
  X_WB.p_WB = FromXyz(pose.position());
  const auto& q = pose.orientation();
  X_WB.q_WB = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  const double norm = X_WB.q_WB.norm();
  if (std::isfinite(norm) && std::abs(norm - 1.0) <= 1e-3) X_WB.q_WB.normalize();
  return X_WB;
}

// The object as the arm needs it: the message's object fields from a scene object.
template <class Message>
void FillObjectFields(const SceneObject& object, Message* out) {
  out->object_class(ObjectClass(object));
  out->shape(ToShapeMsg(object.shape));
}

template <class Message>
Scene SceneFromObjects(const Message& message) {
  const std::string scan = ScanName(message.scan_id());
  if (message.objects().size() > static_cast<size_t>(Scene::kMaxObjects)) {
    throw InputError(fmt::format("{}: {} objects, more than {}", scan, message.objects().size(), Scene::kMaxObjects));
  }
  Scene scene;
  scene.name = scan;
  scene.complete = message.complete();
  if (message.contact_tolerance() != 0.0) scene.contact_tolerance = message.contact_tolerance();
  if (message.friction_max() != 0.0) scene.friction_max = message.friction_max();
  for (const auto& object : message.objects()) {
    SceneObject o;
    o.id = object.id();
    o.is_static = object.is_static();
    o.object_class = object.object_class();
    o.shape = FromShapeMsg(object.shape(), fmt::format("{}: object \"{}\": shape", scan, object.id()));
    o.pose = FromPoseMsg(object.pose());
    o.pose_covariance = object.pose_covariance();  // checked by ValidateScene
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

msg::DetectedObject ToObjectMsg(const SceneObject& object) {
  msg::DetectedObject out;
  out.id(object.id);
  FillObjectFields(object, &out);
  out.pose(ToPoseMsg(object.pose));
  out.confidence(1.0);
  out.is_static(object.is_static);
  out.pose_covariance(object.pose_covariance);
  return out;
}

std::vector<msg::TwoArmPair> ToTwoArmMsgs(const std::vector<TwoArmPair>& pairs, const std::vector<std::string>& ids) {
  std::vector<msg::TwoArmPair> out;
  for (const auto& pair : pairs) {
    msg::TwoArmPair m;
    m.remove(ids[pair.remove]);
    m.hold(ids[pair.hold]);
    out.push_back(std::move(m));
  }
  return out;
}

msg::Status ToStatus(StageStatus status, const std::string& reason) {
  msg::Status out;
  out.code(static_cast<uint8_t>(status));
  out.reason(reason);
  return out;
}

}  // namespace

builtin_interfaces::msg::Time ToTime(Clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  builtin_interfaces::msg::Time out;
  out.sec(static_cast<int32_t>(ns / 1'000'000'000));
  out.nanosec(static_cast<uint32_t>(ns % 1'000'000'000));
  return out;
}

Clock::time_point FromTime(const builtin_interfaces::msg::Time& t) {
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(t.sec()) +
                                                                       std::chrono::nanoseconds(t.nanosec())));
}

geometry_msgs::msg::PoseStamped ToPoseStamped(const Pose& X_FB, const std::string& frame_id, Clock::time_point stamp) {
  geometry_msgs::msg::PoseStamped pose;
  pose.header().stamp(ToTime(stamp));
  pose.header().frame_id(frame_id);
  pose.pose().position().x(X_FB.p_WB.x());
  pose.pose().position().y(X_FB.p_WB.y());
  pose.pose().position().z(X_FB.p_WB.z());
  pose.pose().orientation().w(X_FB.q_WB.w());
  pose.pose().orientation().x(X_FB.q_WB.x());
  pose.pose().orientation().y(X_FB.q_WB.y());
  pose.pose().orientation().z(X_FB.q_WB.z());
  return pose;
}

Pose FromPoseStamped(const geometry_msgs::msg::PoseStamped& message) {
  const auto& p = message.pose().position();
  const auto& q = message.pose().orientation();
  Pose X_FB;
  X_FB.p_WB = {p.x(), p.y(), p.z()};
  X_FB.q_WB = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  if (!X_FB.p_WB.allFinite() || !X_FB.q_WB.coeffs().allFinite() || std::abs(X_FB.q_WB.norm() - 1.0) > 1e-6) {
    throw InputError(fmt::format("pose in \"{}\" is not finite with a unit quaternion", message.header().frame_id()));
  }
  return X_FB;
}

std::string ScanName(std::uint64_t scan_id) { return fmt::format("scan {}", scan_id); }

std::string EscapeForLog(std::string_view text, std::size_t max_length) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= max_length) return out + "…";
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f && byte != '\\') {
      out += c;
    } else {
      out += fmt::format("\\x{:02x}", byte);
    }
  }
  return out;
}

StageStatus FromStatus(const msg::Status& status, const std::string& where) {
  if (status.code() > static_cast<uint8_t>(StageStatus::kInternal)) {
    throw InputError(fmt::format("{}: unknown status code {}", where, static_cast<int>(status.code())));
  }
  return static_cast<StageStatus>(status.code());
}

Scene SceneFromDetected(const msg::DetectedObjects& message) { return SceneFromObjects(message); }
Scene SceneFromRefined(const msg::RefinedObjects& message) { return SceneFromObjects(message); }

msg::DetectedObjects ToDetectedMsg(const Scene& scene, std::uint64_t scan_id, Clock::time_point stamp) {
  msg::DetectedObjects out;
  out.header().stamp(ToTime(stamp));
  out.header().frame_id("world");
  out.scan_id(scan_id);
  out.complete(scene.complete);
  out.contact_tolerance(scene.contact_tolerance);
  out.friction_max(scene.friction_max);
  for (const auto& object : scene.objects) out.objects().push_back(ToObjectMsg(object));
  return out;
}

msg::RefinedObjects ToRefinedMsg(const msg::DetectedObjects& input, const RefineStageResult& result,
                                 const std::string& algorithm) {
  msg::RefinedObjects out;
  out.header(input.header());
  out.scan_id(input.scan_id());
  out.status(ToStatus(result.status, result.reason));
  out.complete(input.complete());
  out.contact_tolerance(input.contact_tolerance());
  out.friction_max(input.friction_max());
  if (result.status == StageStatus::kOk) {
    for (const auto& object : result.scene.objects) out.objects().push_back(ToObjectMsg(object));
  } else {
    out.objects(input.objects());  // relayed untouched: the reason says what is wrong with them
  }
  auto& r = out.result();
  r.algorithm(algorithm);
  r.success(result.result.success);
  r.why(std::string(RefineLimitText(result.result.stopped_by)));
  r.nodes(static_cast<uint32_t>(result.result.nodes));
  r.depth(static_cast<uint32_t>(result.result.depth));
  r.time_ms(result.result.time_ms);
  r.initial_total_dop(result.result.initial_total_dop);
  r.final_total_dop(result.result.final_total_dop);
  for (const auto& t : result.result.translations_W) r.translations().push_back(ToVector3(t));
  for (const auto& move : result.moves) {
    r.moved_m().push_back(move.translation_m);
    r.rotated_deg().push_back(move.rotation_deg);
  }
  r.left_bound(result.left_bound);
  r.settled(result.settled);
  return out;
}

msg::SupportGraph ToGraphMsg(const SupportGraph& graph, const std_msgs::msg::Header& header, std::uint64_t scan_id) {
  msg::SupportGraph out;
  out.header(header);
  out.scan_id(scan_id);
  out.status(ToStatus(graph.status, graph.reason));
  out.mode(std::string(AnalysisModeName(graph.mode)));
  for (size_t i = 0; i < graph.ids.size(); ++i) {
    msg::GraphObject o;
    o.id(graph.ids[i]);
    o.is_static(graph.is_static[i]);
    o.centroid(ToPoint(graph.centroids_W[i]));
    if (i < graph.objects.size()) {
      FillObjectFields(graph.objects[i], &o);
      o.pose().pose(ToPoseMsg(graph.objects[i].pose));
      o.pose().covariance(graph.objects[i].pose_covariance);
    }
    o.p_safe(i < graph.p_safe.size() ? graph.p_safe[i] : 0.0);
    out.objects().push_back(std::move(o));
  }
  for (const auto& c : graph.contacts) {
    msg::Contact m;
    m.a(graph.ids[c.a]);
    m.b(graph.ids[c.b]);
    m.type(c.type == ContactType::kPolygon   ? msg::Contact_Constants::POLYGON
           : c.type == ContactType::kSegment ? msg::Contact_Constants::SEGMENT
                                             : msg::Contact_Constants::POINT);
    for (const auto& p : c.points_W) m.points().push_back(ToPoint(p));
    m.normal(ToVector3(c.n_W));
    out.contacts().push_back(std::move(m));
  }
  for (const auto& [a, b] : graph.act) {
    msg::Relation r;
    r.a(graph.ids[a]);
    r.b(graph.ids[b]);
    r.probability(1.0);
    r.direct(true);
    out.act().push_back(std::move(r));
  }
  for (const auto& s : graph.supp) {
    msg::Relation r;
    r.a(graph.ids[s.a]);
    r.b(graph.ids[s.b]);
    r.probability(s.probability);
    r.direct(s.direct);
    out.supp().push_back(std::move(r));
  }
  for (int u : graph.unexplained) out.unexplained().push_back(graph.ids[u]);
  out.two_arm(ToTwoArmMsgs(graph.two_arm, graph.ids));
  out.samples(static_cast<uint32_t>(graph.samples));
  out.time_ms(graph.time_ms);
  return out;
}

SupportGraph GraphFromMsg(const msg::SupportGraph& message) {
  const std::string scan = ScanName(message.scan_id());
  SupportGraph graph;
  graph.status = FromStatus(message.status(), scan);
  graph.reason = message.status().reason();
  const std::optional<AnalysisMode> mode = ParseAnalysisMode(message.mode());
  if (!mode) throw InputError(fmt::format("{}: unknown support mode \"{}\"", scan, message.mode()));
  graph.mode = *mode;
  if (message.objects().size() > static_cast<size_t>(Scene::kMaxObjects)) {
    throw InputError(fmt::format("{}: {} objects, more than {}", scan, message.objects().size(), Scene::kMaxObjects));
  }
  std::map<std::string, int> index;
  for (const auto& o : message.objects()) {
    const Eigen::Vector3d c = FromXyz(o.centroid());
    if (!c.allFinite()) throw InputError(fmt::format("{}: object \"{}\": centroid is not finite", scan, o.id()));
    if (!index.emplace(o.id(), static_cast<int>(graph.ids.size())).second) {
      throw InputError(fmt::format("{}: object id \"{}\" appears twice", scan, o.id()));
    }
    graph.ids.push_back(o.id());
    graph.is_static.push_back(o.is_static());
    graph.centroids_W.push_back(c);
    SceneObject object;
    object.id = o.id();
    object.is_static = o.is_static();
    object.object_class = o.object_class();
    object.shape = FromShapeMsg(o.shape(), fmt::format("{}: object \"{}\": shape", scan, o.id()));
    object.pose = FromPoseMsg(o.pose().pose());
    object.pose_covariance = o.pose().covariance();
    graph.objects.push_back(std::move(object));
  }
  const auto find = [&](const std::string& id, const char* what) {
    const auto it = index.find(id);
    if (it == index.end()) throw InputError(fmt::format("{}: {} names unknown object \"{}\"", scan, what, id));
    return it->second;
  };
  for (const auto& r : message.supp()) {
    if (!(r.probability() >= 0.0 && r.probability() <= 1.0)) {
      throw InputError(fmt::format("{}: SUPP(\"{}\", \"{}\") has probability {} outside [0, 1]", scan, r.a(), r.b(),
                                   r.probability()));
    }
    graph.supp.push_back({find(r.a(), "a SUPP relation"), find(r.b(), "a SUPP relation"), r.probability(), r.direct()});
  }
  for (const auto& r : message.act())
    graph.act.emplace_back(find(r.a(), "an ACT relation"), find(r.b(), "an ACT relation"));
  for (const auto& id : message.unexplained()) graph.unexplained.push_back(find(id, "the unexplained list"));
  for (const auto& pair : message.two_arm()) {
    graph.two_arm.push_back({find(pair.remove(), "a two-arm pair"), find(pair.hold(), "a two-arm pair")});
  }
  if (message.samples() > 1) {
    if (message.samples() > static_cast<uint32_t>(CsoSettings::kMaxSamples)) {
      throw InputError(
          fmt::format("{}: {} pose samples, more than {}", scan, message.samples(), CsoSettings::kMaxSamples));
    }
    graph.samples = static_cast<int>(message.samples());
    for (const auto& o : message.objects()) graph.p_safe.push_back(o.p_safe());
  }
  graph.time_ms = message.time_ms();
  return graph;
}

msg::Candidates ToCandidatesMsg(const CandidateRanking& ranking, const SupportGraph& graph,
                                const std_msgs::msg::Header& header, std::uint64_t scan_id) {
  const auto& ids = graph.ids;
  msg::Candidates out;
  out.header(header);
  out.scan_id(scan_id);
  out.status(ToStatus(ranking.status, ranking.reason));
  out.mode(std::string(AnalysisModeName(ranking.mode)));
  for (const auto& r : ranking.ranking) {
    msg::Candidate c;
    c.id(ids[r.object]);
    c.expected_cost(r.expected_cost);
    c.p_safe(r.p_safe);
    for (int w : r.would_move) c.would_move().push_back(ids[w]);
    if (static_cast<size_t>(r.object) < graph.objects.size()) {
      const SceneObject& object = graph.objects[r.object];
      FillObjectFields(object, &c);
      c.pose().pose(ToPoseMsg(object.pose));
      c.pose().covariance(object.pose_covariance);
    }
    c.samples(static_cast<uint32_t>(r.samples));
    out.ranking().push_back(std::move(c));
  }
  for (int u : ranking.unexplained) out.unexplained().push_back(ids[u]);
  out.two_arm(ToTwoArmMsgs(ranking.two_arm, ids));
  out.decided_at(ToTime(Clock::now()));
  return out;
}

}  // namespace pilesafe::services
