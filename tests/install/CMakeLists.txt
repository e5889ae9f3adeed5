# The installed package as a cell runs it (tests/install/install_test.sh).
add_test(NAME install.cell_runs_from_the_installed_files
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${PILESAFE_SANITIZE}")
set_tests_properties(install.cell_runs_from_the_installed_files PROPERTIES LABELS integration TIMEOUT 300)
