# The algorithms, one library per module. Dependencies between modules are explicit here.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(collision)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(contact)
add_subdirectory(support)
add_subdirectory(decide)
