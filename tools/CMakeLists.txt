add_subdirectory(pilesafe)
