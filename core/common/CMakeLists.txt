add_library(pilesafe_common INTERFACE)
add_library(pilesafe::common ALIAS pilesafe_common)
target_include_directories(pilesafe_common INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(pilesafe_common INTERFACE Eigen3::Eigen fmt::fmt)
