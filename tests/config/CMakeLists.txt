seamtrack_test(config_tests SOURCES config_test.cpp bad_configs_test.cpp
  DEPS seamtrack_config LABELS config)
