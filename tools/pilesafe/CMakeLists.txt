# The `pilesafe` command-line tool. CLI11 is included by main.cc only (it is slow to compile).
add_executable(pilesafe
  main.cc
  overlaps_command.cc)
pilesafe_target_defaults(pilesafe)
target_link_libraries(pilesafe PRIVATE
  pilesafe::collision pilesafe::io
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
