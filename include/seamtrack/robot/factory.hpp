// From the `robot:` config section to a channel and client options (start-up only).
#pragma once

#include <memory>

#include "seamtrack/config/robot_config.hpp"
#include "seamtrack/robot/channels.hpp"
#include "seamtrack/robot/client.hpp"

namespace seamtrack::robot {

// Opens the configured link; throws DeviceError when it cannot.
std::unique_ptr<Channel> make_channel(const config::RobotConfig& c);
ClientOptions client_options(const config::RobotConfig& c);
SerialSettings serial_settings(const config::RobotConfig& c);
CanSettings can_settings(const config::RobotConfig& c);

}  // namespace seamtrack::robot
