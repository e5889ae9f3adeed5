# The DDS services: thin layers that read topics, call core/pipeline and publish.

# What every service shares: the DDS node, message conversions, config, health, process setup.
add_library(pilesafe_service_common STATIC
  common/dds_node.cc common/convert.cc common/point_cloud.cc common/service_config.cc common/health_reporter.cc
  common/process.cc common/systemd_notify.cc common/markers.cc)
add_library(pilesafe::service_common ALIAS pilesafe_service_common)
pilesafe_target_defaults(pilesafe_service_common)
target_link_libraries(pilesafe_service_common
  PUBLIC pilesafe::dds_types pilesafe::pipeline pilesafe::detect spdlog::spdlog
  PRIVATE pilesafe::proto pilesafe::io pilesafe::data_dir PkgConfig::SYSTEMD fmt::fmt)

# The services as classes, so that pilesafed, the tests and the benchmarks run them in-process.
add_library(pilesafe_services STATIC
  refiner/refiner_service.cc support/support_service.cc decision/decision_service.cc detector/detector_service.cc)
add_library(pilesafe::services ALIAS pilesafe_services)
pilesafe_target_defaults(pilesafe_services)
target_link_libraries(pilesafe_services PUBLIC pilesafe::service_common PRIVATE fmt::fmt)

# Capture and replay of topics as raw bytes (pilesafe record / replay / capture info).
add_library(pilesafe_capture STATIC capture/capture.cc capture/mcap_export.cc)
add_library(pilesafe::capture ALIAS pilesafe_capture)
pilesafe_target_defaults(pilesafe_capture)
target_link_libraries(pilesafe_capture PUBLIC pilesafe::service_common PRIVATE pilesafe::proto pilesafe::io pilesafe::data_dir fmt::fmt)

foreach(service refiner support decision detector)
  add_executable(pilesafe-${service} ${service}/main.cc)
  pilesafe_target_defaults(pilesafe-${service})
  target_link_libraries(pilesafe-${service} PRIVATE pilesafe::services)
endforeach()
add_executable(pilesafed pilesafed/main.cc)
pilesafe_target_defaults(pilesafed)
target_link_libraries(pilesafed PRIVATE pilesafe::services)
