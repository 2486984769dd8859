seamtrack_stage(log SOURCES log.cpp rt_log.cpp
  DEPS seamtrack_common spdlog::spdlog fmt::fmt PkgConfig::SYSTEMD)
