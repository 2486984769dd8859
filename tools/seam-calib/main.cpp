// seam-calib: sensor calibration and checks. Subcommands live in their own files.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "commands.hpp"
#include "seamtrack/common/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"seam-calib: calibrate and check a laser-stripe sensor"};
  app.require_subcommand(1);
  seamtrack::tools::add_camera(app);
  seamtrack::tools::add_hand_eye(app);
  seamtrack::tools::add_laser_plane(app);
  seamtrack::tools::add_verify(app);
  seamtrack::tools::add_check_gains(app);
  seamtrack::tools::add_simulate(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const seamtrack::Error& e) {
    std::fprintf(stderr, "seam-calib: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {  // OpenCV and the standard library
    std::fprintf(stderr, "seam-calib: error: %s\n", e.what());
    return 1;
  }
  return seamtrack::tools::exit_code();
}
