add_library(pilesafe_common INTERFACE)
add_library(pilesafe::common ALIAS pilesafe_common)
target_include_directories(pilesafe_common INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(pilesafe_common INTERFACE Eigen3::Eigen fmt::fmt)

# Where the shipped data is found at run time (core/common/data_dir.h).
add_library(pilesafe_data_dir STATIC data_dir.cc)
add_library(pilesafe::data_dir ALIAS pilesafe_data_dir)
pilesafe_target_defaults(pilesafe_data_dir)
target_link_libraries(pilesafe_data_dir PUBLIC pilesafe::common PRIVATE fmt::fmt)
