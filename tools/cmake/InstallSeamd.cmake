# Runs at `cmake --install` time (install(CODE) in tools/seamd/CMakeLists.txt),
# so the paths follow the prefix given then (--prefix), not only the configured
# one. Installs the systemd unit with its ExecStart naming the installed seamd,
# and the daemon's default configuration under /etc for the /usr prefix,
# <prefix>/etc otherwise (GNUInstallDirs' rule for SYSCONFDIR).
# In: SEAMTRACK_SOURCE_DIR, SEAMTRACK_BUILD_DIR, SEAMTRACK_BINDIR, SEAMTRACK_DOCDIR.
set(prefix "${CMAKE_INSTALL_PREFIX}")
if(prefix STREQUAL "/usr")
  set(etc "/etc")
else()
  set(etc "${prefix}/etc")
endif()
set(SEAMD_PATH "${prefix}/${SEAMTRACK_BINDIR}/seamd")
set(SEAMTRACK_CONFIG_FILE "${etc}/seamtrack/seamtrack.yaml")
set(SEAMTRACK_DOC_DIR "${prefix}/${SEAMTRACK_DOCDIR}")
configure_file("${SEAMTRACK_SOURCE_DIR}/systemd/seamd.service.in" "${SEAMTRACK_BUILD_DIR}/systemd/seamd.service" @ONLY)
file(INSTALL "${SEAMTRACK_BUILD_DIR}/systemd/seamd.service" DESTINATION "${prefix}/lib/systemd/system")
file(INSTALL "${SEAMTRACK_SOURCE_DIR}/config/seamtrack.yaml" DESTINATION "${etc}/seamtrack")
