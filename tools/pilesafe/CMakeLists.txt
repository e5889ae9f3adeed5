# The `pilesafe` command-line tool. CLI11 is included by main.cc only (it is slow to compile).
add_executable(pilesafe
  main.cc
  loaded_scene.cc
  overlaps_command.cc
  support_command.cc
  decide_command.cc
  oracle_command.cc
  generate_command.cc
  eval_support_command.cc
  refine_command.cc
  eval_refine_command.cc
  eval_noise_command.cc
  unload_loop.cc
  unload_command.cc
  cell_command.cc
  scan_command.cc
  parallel_jobs.cc
  learning_data.cc
  learn_commands.cc
  eval_decide_command.cc
  capture_commands.cc
  soak_command.cc
  operator_commands.cc
  detect_command.cc)
pilesafe_target_defaults(pilesafe)
target_link_libraries(pilesafe PRIVATE
  pilesafe::collision pilesafe::io pilesafe::pcd pilesafe::support pilesafe::decide pilesafe::sim pilesafe::refine
  pilesafe::pipeline pilesafe::detect pilesafe::fpfh_ndt pilesafe::services pilesafe::learn pilesafe::learn_data pilesafe::metrics pilesafe::capture
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
