#include "core/io/scene_io.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/json_structure.h"
#include "proto/scene.pb.h"

namespace pilesafe {
namespace {

constexpr int kDefaultSegments = 36;
constexpr double kUnitQuaternionSlack = 1e-3;

// Builds error messages of the form `source: object "id": field: problem`.
class Context {
 public:
  Context(std::string_view source, std::string object) : source_(source), object_(std::move(object)) {}
  [[noreturn]] void Fail(std::string_view field, std::string_view problem) const {
    throw InputError(fmt::format("{}: object \"{}\": {}: {}", source_, object_, field, problem));
  }
  double Finite(double x, std::string_view field) const {
    if (!std::isfinite(x)) Fail(field, fmt::format("{} is not a finite number", x));
    return x;
  }

 private:
  std::string_view source_;
  std::string object_;
};

Eigen::Vector3d ToVector3(const google::protobuf::RepeatedField<double>& values, std::string_view field,
                          const Context& context) {
  if (values.size() != 3) context.Fail(field, fmt::format("has {} numbers, expected 3", values.size()));
  return {context.Finite(values[0], field), context.Finite(values[1], field), context.Finite(values[2], field)};
}

Shape ToShape(const proto::Object& object, const Context& context) {
  const proto::Shape& shape = object.shape();
  const auto segments = [](uint32_t s) { return s == 0 ? kDefaultSegments : static_cast<int>(s); };
  switch (shape.kind_case()) {
    case proto::Shape::kBox: return Box{ToVector3(shape.box().size(), "shape.box.size", context)};
    case proto::Shape::kCylinder:
      return Cylinder{context.Finite(shape.cylinder().radius(), "shape.cylinder.radius"),
                      context.Finite(shape.cylinder().height(), "shape.cylinder.height"),
                      segments(shape.cylinder().segments())};
    case proto::Shape::kBarrel:
      return Barrel{context.Finite(shape.barrel().end_radius(), "shape.barrel.end_radius"),
                    context.Finite(shape.barrel().mid_radius(), "shape.barrel.mid_radius"),
                    context.Finite(shape.barrel().height(), "shape.barrel.height"),
                    segments(shape.barrel().segments())};
    case proto::Shape::kConvex: {
      Convex convex;
      for (int i = 0; i < shape.convex().vertices_size(); ++i) {
        const auto& list = shape.convex().vertices(i);
        const std::string field = fmt::format("shape.convex.vertices[{}]", i);
        if (list.values_size() != 3) context.Fail(field, "expected [x, y, z]");
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k) {
          if (!list.values(k).has_number_value()) context.Fail(field, "expected numbers");
          v(k) = context.Finite(list.values(k).number_value(), field);
        }
        convex.vertices_B.push_back(v);
      }
      return convex;
    }
    case proto::Shape::KIND_NOT_SET: break;
  }
  context.Fail("shape", "missing (one of box, cylinder, barrel, convex)");
}

Pose ToPose(const proto::Object& object, const Context& context) {
  if (!object.has_pose()) context.Fail("pose", "missing");
  Pose pose;
  pose.p_WB = ToVector3(object.pose().position(), "pose.position", context);
  const auto& q = object.pose().orientation();
  if (q.size() != 4) {
    context.Fail("pose.orientation", fmt::format("has {} numbers, expected [w, x, y, z]", q.size()));
  }
  for (double c : q) context.Finite(c, "pose.orientation");
  pose.q_WB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const double norm = pose.q_WB.norm();
  if (norm < 1e-12) context.Fail("pose.orientation", "is a zero quaternion");
  if (std::abs(norm - 1.0) > kUnitQuaternionSlack) {
    context.Fail("pose.orientation", fmt::format("is not a unit quaternion (norm {})", norm));
  }
  // A quaternion already unit to rounding is kept as it is, so that a scene written and read
  // back is equal to the one written (normalising again can move its last bits).
  if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon()) pose.q_WB.normalize();
  return pose;
}

std::vector<SceneObject> ToObjects(const google::protobuf::RepeatedPtrField<proto::Object>& in, std::string_view source,
                                   std::string_view list) {
  std::vector<SceneObject> out;
  for (int i = 0; i < in.size(); ++i) {
    const proto::Object& object = in[i];
    if (object.id().empty()) {
      throw InputError(fmt::format("{}: {}[{}]: id: missing", source, list, i));
    }
    const Context context(source, object.id());
    SceneObject o;
    o.id = object.id();
    o.is_static = object.static_();
    o.shape = ToShape(object, context);
    o.pose = ToPose(object, context);
    if (object.has_mass()) o.mass = context.Finite(object.mass(), "mass");
    if (object.has_friction()) o.friction = context.Finite(object.friction(), "friction");
    o.surface = object.surface();
    if (const int n = object.pose_covariance_size(); n != 0) {
      if (n != 36) context.Fail("pose_covariance", fmt::format("has {} numbers, expected 36 (6 × 6, row-major)", n));
      for (int k = 0; k < 36; ++k) o.pose_covariance[k] = context.Finite(object.pose_covariance(k), "pose_covariance");
    }
    o.object_class = object.object_class();
    out.push_back(std::move(o));
  }
  return out;
}

void FromObjects(const std::vector<SceneObject>& in, google::protobuf::RepeatedPtrField<proto::Object>* out) {
  for (const auto& o : in) {
    proto::Object& object = *out->Add();
    object.set_id(o.id);
    object.set_static_(o.is_static);
    proto::Shape& shape = *object.mutable_shape();
    if (const auto* box = std::get_if<Box>(&o.shape)) {
      for (double s : box->size) shape.mutable_box()->add_size(s);
    } else if (const auto* cylinder = std::get_if<Cylinder>(&o.shape)) {
      shape.mutable_cylinder()->set_radius(cylinder->radius);
      shape.mutable_cylinder()->set_height(cylinder->height);
      shape.mutable_cylinder()->set_segments(cylinder->segments);
    } else if (const auto* barrel = std::get_if<Barrel>(&o.shape)) {
      shape.mutable_barrel()->set_end_radius(barrel->end_radius);
      shape.mutable_barrel()->set_mid_radius(barrel->mid_radius);
      shape.mutable_barrel()->set_height(barrel->height);
      shape.mutable_barrel()->set_segments(barrel->segments);
    } else {
      for (const auto& v : std::get<Convex>(o.shape).vertices_B) {
        auto& list = *shape.mutable_convex()->add_vertices();
        for (double c : v) list.add_values()->set_number_value(c);
      }
    }
    for (double c : o.pose.p_WB) object.mutable_pose()->add_position(c);
    const Eigen::Quaterniond& q = o.pose.q_WB;
    for (double c : {q.w(), q.x(), q.y(), q.z()}) object.mutable_pose()->add_orientation(c);
    if (o.mass) object.set_mass(*o.mass);
    if (o.friction) object.set_friction(*o.friction);
    object.set_surface(o.surface);
    if (o.pose_covariance != PoseCovariance{}) {
      for (double c : o.pose_covariance) object.add_pose_covariance(c);
    }
    object.set_object_class(o.object_class);
  }
}

}  // namespace

SceneFile ParseSceneFileJson(std::string_view json, std::string_view source) {
  CheckJsonStructure(json, source);
  proto::Scene message;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), &message, options);
  if (!status.ok()) {
    std::string why = status.message().as_string();
    if (const auto at = why.find("Cannot find field."); at != std::string::npos) {
      why.replace(at, std::string("Cannot find field.").size(), "unknown field");
    }
    throw InputError(fmt::format("{}: not a valid scene: {}", source, why));
  }
  SceneFile file;
  Scene& scene = file.scene;
  scene.name = message.name();
  if (message.has_friction_max()) scene.friction_max = message.friction_max();
  if (message.has_contact_tolerance()) scene.contact_tolerance = message.contact_tolerance();
  if (message.has_complete()) scene.complete = message.complete();
  scene.objects = ToObjects(message.objects(), source, "objects");
  file.points = message.points();
  file.truth = ToObjects(message.truth().objects(), source, "truth.objects");
  if (message.has_generator()) {
    const proto::Generator& g = message.generator();
    file.generator = GeneratorInfo{g.seed(),        static_cast<int>(g.tries()),   g.max_penetration(),
                                   g.kind(),        static_cast<int>(g.objects()), g.noise_t(),
                                   g.noise_r_deg(), static_cast<int>(g.detect())};
  }
  ValidateSceneFile(file, source);
  return file;
}

Scene ParseSceneJson(std::string_view json, std::string_view source) { return ParseSceneFileJson(json, source).scene; }

SceneFile ReadSceneFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the scene file", path.string()));
  std::error_code error;
  if (const auto size = std::filesystem::file_size(path, error); !error && size > kMaxSceneFileBytes) {
    throw InputError(
        fmt::format("{}: {} bytes, more than the {} a scene file may have", path.string(), size, kMaxSceneFileBytes));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSceneFileJson(text.str(), path.string());
}

Scene ReadScene(const std::filesystem::path& path) { return ReadSceneFile(path).scene; }

std::string SceneToJson(const SceneFile& file) {
  const Scene& scene = file.scene;
  proto::Scene message;
  message.set_name(scene.name);
  message.set_friction_max(scene.friction_max);
  message.set_contact_tolerance(scene.contact_tolerance);
  message.set_complete(scene.complete);
  FromObjects(scene.objects, message.mutable_objects());
  message.set_points(file.points);
  FromObjects(file.truth, message.mutable_truth()->mutable_objects());
  if (file.generator) {
    const GeneratorInfo& g = *file.generator;
    proto::Generator& out = *message.mutable_generator();
    out.set_seed(g.seed);
    out.set_tries(g.tries);
    out.set_max_penetration(g.max_penetration);
    out.set_kind(g.kind);
    out.set_objects(g.objects);
    out.set_noise_t(g.noise_t);
    out.set_noise_r_deg(g.noise_r_deg);
    out.set_detect(g.detect);
  }
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print scene: " + status.message().as_string());
  return json;
}

std::string SceneToJson(const Scene& scene) { return SceneToJson(SceneFile{.scene = scene}); }

void WriteSceneFile(const SceneFile& file, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << SceneToJson(file);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the scene file", path.string()));
}

void WriteSceneFile(const Scene& scene, const std::filesystem::path& path) {
  WriteSceneFile(SceneFile{.scene = scene}, path);
}

std::vector<Shape> ReadCatalogueFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read the catalogue", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  CheckJsonStructure(text.str(), path.string());
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not JSON: {}", path.string(), e.what()));
  }
  if (!list.is_array() || list.empty())
    throw InputError(fmt::format("{}: the catalogue must be a non-empty list of shapes", path.string()));
  // Each entry is checked as the shape of an object in a scene file.
  nlohmann::json scene = {{"objects", nlohmann::json::array()}};
  for (size_t i = 0; i < list.size(); ++i) {
    scene["objects"].push_back({{"id", fmt::format("entry {}", i)},
                                {"shape", list[i]},
                                {"pose", {{"position", {0, 0, 0}}, {"orientation", {1, 0, 0, 0}}}}});
  }
  std::vector<Shape> catalogue;
  for (const auto& object : ParseSceneJson(scene.dump(), path.string()).objects) {
    if (!std::holds_alternative<Box>(object.shape) && !std::holds_alternative<Cylinder>(object.shape)) {
      throw InputError(fmt::format("{}: {} is a {}; the catalogue holds boxes and cylinders", path.string(), object.id,
                                   ShapeKindName(object.shape)));
    }
    catalogue.push_back(object.shape);
  }
  return catalogue;
}

}  // namespace pilesafe
