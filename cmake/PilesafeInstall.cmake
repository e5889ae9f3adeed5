# Install rules and the Debian package (docs/operations.md). Debian's layout with the prefix /usr:
# programs in /usr/bin, data in /usr/share/pilesafe, configs in /etc/pilesafe, state in
# /var/lib/pilesafe (made by tmpfiles.d), units in /lib/systemd/system.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix (Debian's /usr by default)" FORCE)
endif()
include(GNUInstallDirs)

set(PILESAFE_DATADIR ${CMAKE_INSTALL_DATADIR}/pilesafe)
set(PILESAFE_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/pilesafe)
set(PILESAFE_STATEDIR ${CMAKE_INSTALL_FULL_LOCALSTATEDIR}/lib/pilesafe)
# -DPILESAFE_UNITDIR=... overrides where the systemd units go.
if(NOT PILESAFE_UNITDIR)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(PILESAFE_UNITDIR /lib/systemd/system)
  else()
    set(PILESAFE_UNITDIR ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
  endif()
endif()

# The build tree's own share/pilesafe, so that programs run from the build find the data the
# same way as installed ones (core/common/data_dir.h): links to the sources' folders.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/pilesafe)
foreach(link dds models)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/deploy/${link} ${PROJECT_BINARY_DIR}/share/pilesafe/${link} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/idl ${PROJECT_BINARY_DIR}/share/pilesafe/idl SYMBOLIC)

install(TARGETS pilesafe pilesafed pilesafe-refiner pilesafe-support pilesafe-decision pilesafe-detector
                pilesafe-driver-kinect pilesafe-driver-sr4000 pilesafe-driver-fotonic pilesafe-driver-sick-lms200
                pilesafe-arm-client
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES deploy/dds/pilesafe_qos.xml DESTINATION ${PILESAFE_DATADIR}/dds)
install(FILES deploy/dds/security/governance.xml DESTINATION ${PILESAFE_DATADIR}/dds/security)
install(PROGRAMS deploy/dds/security/make_identities.sh DESTINATION ${PILESAFE_DATADIR}/dds/security)
install(FILES deploy/models/support_random_forest.json DESTINATION ${PILESAFE_DATADIR}/models)
install(DIRECTORY idl/ DESTINATION ${PILESAFE_DATADIR}/idl FILES_MATCHING PATTERN "*.idl" PATTERN "*.msg")
install(DIRECTORY deploy/examples/ DESTINATION ${PILESAFE_DATADIR}/examples)
# pilesafe_msgs as a ROS 2 package, for a colcon workspace (docs/interfaces.md, "ROS 2").
install(FILES idl/pilesafe_msgs/package.xml idl/pilesafe_msgs/CMakeLists.txt
        DESTINATION ${PILESAFE_DATADIR}/ros2/pilesafe_msgs)
install(DIRECTORY idl/pilesafe_msgs/msg/ DESTINATION ${PILESAFE_DATADIR}/ros2/pilesafe_msgs/msg
        FILES_MATCHING PATTERN "*.msg")
install(DIRECTORY examples/arm_client DESTINATION ${PILESAFE_DATADIR}/examples)
install(DIRECTORY deploy/config/ DESTINATION ${PILESAFE_CONFDIR})
install(FILES docs/operations.md docs/interfaces.md docs/design.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Units, sysusers.d and tmpfiles.d entries, written with the installed paths.
foreach(unit pilesafed.service pilesafe-driver@.service)
  configure_file(deploy/systemd/${unit}.in ${PROJECT_BINARY_DIR}/systemd/${unit} @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/systemd/${unit} DESTINATION ${PILESAFE_UNITDIR})
endforeach()
configure_file(deploy/systemd/pilesafe.tmpfiles.in ${PROJECT_BINARY_DIR}/systemd/pilesafe.tmpfiles.conf @ONLY)
install(FILES deploy/systemd/pilesafe.sysusers DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/sysusers.d RENAME pilesafe.conf)
install(FILES ${PROJECT_BINARY_DIR}/systemd/pilesafe.tmpfiles.conf DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/tmpfiles.d
        RENAME pilesafe.conf)

# The .deb (cmake/package.sh). Its dependencies are the shared libraries the programs need, found
# by dpkg-shlibdeps; the configs in /etc are conffiles (deploy/debian/conffiles lists them).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pilesafe)
set(CPACK_PACKAGE_VENDOR pilesafe)
set(CPACK_PACKAGE_CONTACT "pilesafe maintainers <pilesafe@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Safe object extraction from piles: perception-to-decision services over DDS")
set(CPACK_PACKAGE_INSTALL_DIRECTORY /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/deploy/debian/conffiles
                                       ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
                                       ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
                                       ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
