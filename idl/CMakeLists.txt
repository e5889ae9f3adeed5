# Protobuf schemas of pilesafe's files (scenes; later captures and configs).
add_library(pilesafe_proto STATIC proto/scene.proto)
add_library(pilesafe::proto ALIAS pilesafe_proto)
target_link_libraries(pilesafe_proto PUBLIC protobuf::libprotobuf)
target_include_directories(pilesafe_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET pilesafe_proto LANGUAGE cpp)
