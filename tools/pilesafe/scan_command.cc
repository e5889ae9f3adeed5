#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/pcd_io.h"
#include "core/io/scene_io.h"
#include "core/sim/range_sensor.h"
#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {

Pose SensorPose(const std::vector<double>& xyz_rpy_deg) {
  if (xyz_rpy_deg.empty()) return DefaultSensorPose();
  if (xyz_rpy_deg.size() != 6) {
    throw InputError(
        fmt::format("--pose takes 6 numbers (x y z metres, roll pitch yaw degrees), got {}", xyz_rpy_deg.size()));
  }
  const double deg = std::numbers::pi / 180.0;
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(xyz_rpy_deg[0], xyz_rpy_deg[1], xyz_rpy_deg[2]);
  X_WS.q_WB = RollPitchYaw(xyz_rpy_deg[3] * deg, xyz_rpy_deg[4] * deg, xyz_rpy_deg[5] * deg);
  if (!X_WS.p_WB.allFinite() || !X_WS.q_WB.coeffs().allFinite()) throw InputError("--pose has non-finite numbers");
  return X_WS;
}

int RunScan(const ScanOptions& options) {
  const Scene scene = ReadScene(options.scene_path);
  const RangeSensor sensor = SensorByName(options.sensor);
  const Pose X_WS = SensorPose(options.pose);
  const auto start = std::chrono::steady_clock::now();
  const RangeScan scan = SimulateScan(scene, sensor, X_WS, options.seed);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  PcdCloud cloud{static_cast<std::uint32_t>(scan.width),
                 static_cast<std::uint32_t>(scan.height),
                 scan.points_S,
                 scan.intensity,
                 {scan.object.begin(), scan.object.end()},
                 X_WS};
  WritePcdFile(cloud, options.output);

  nlohmann::ordered_json visible = nlohmann::ordered_json::object();
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!scene.objects[i].is_static) visible[scene.objects[i].id] = scan.visible_fraction[i];
  }
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"points", scan.returns()}, {"width", scan.width},    {"height", scan.height},
                                        {"sensor", sensor.name},    {"file", options.output}, {"time_ms", ms},
                                        {"visible", visible}}
                     .dump(2)
              << "\n";
    return 0;
  }
  int seen = 0;
  for (const auto& [id, fraction] : visible.items()) seen += fraction.get<double>() > 0.0 ? 1 : 0;
  fmt::print("{}: {} scan, {} × {} rays, {} returns, {} of {} movable objects in view, {:.0f} ms → {}\n",
             options.scene_path, sensor.name, scan.width, scan.height, scan.returns(), seen, visible.size(), ms,
             options.output);
  return 0;
}

Command ScanCommand() {
  auto o = std::make_shared<ScanOptions>();
  return {"scan", "A simulated range scan of a scene (kinect, sr4000, fotonic, sick_lms200), written as PCD.",
          [o](Arguments& args) {
            args.Add({.names = "scene", .target = &o->scene_path, .help = "Scene file (JSON)", .required = true});
            args.Add({.names = "--sensor",
                      .target = &o->sensor,
                      .help = "kinect, sr4000, fotonic or sick_lms200",
                      .check = {.choices = {"kinect", "sr4000", "fotonic", "sick_lms200"}}});
            args.Add({.names = "--pose",
                      .target = &o->pose,
                      .help = "Sensor pose X Y Z ROLL PITCH YAW (metres, degrees about fixed x, y, z; sensor x "
                              "forward, z up); default 1.5 m in front of the open end, 1.6 m high, looking in, 20 "
                              "degrees down",
                      .expected = 6});
            args.Add({.names = "--seed", .target = &o->seed, .help = "Seed of the range noise"});
            args.Add({.names = "-o,--output",
                      .target = &o->output,
                      .help = "PCD file to write (x, y, z, intensity, label)",
                      .required = true});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunScan(*o); }};
}

}  // namespace pilesafe::cli
