# Programs that show an integrator how to use pilesafe; each is built and tested.
add_executable(pilesafe-arm-client arm_client/main.cc)
pilesafe_target_defaults(pilesafe-arm-client)
target_link_libraries(pilesafe-arm-client PRIVATE pilesafe::dds_types pilesafe::data_dir CLI11::CLI11)
