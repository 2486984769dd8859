// The V4L2 source against what the host has: no V4L2 at all. Streaming is
// tested for real in the QEMU guest (tests/vm, vmtest-v4l2).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "seamtrack/capture/v4l2_source.hpp"
#include "seamtrack/common/error.hpp"

using namespace seamtrack;

namespace {
std::string start_error(const std::string& device) {
  config::CaptureConfig c = config::default_capture(640, 480);
  c.device = device;
  capture::V4l2Source s(c);
  try {
    s.start();
  } catch (const DeviceError& e) {
    EXPECT_EQ(s.fd(), -1) << "a failed start must leave nothing open";
    return e.what();
  }
  return "started";
}
}  // namespace

TEST(V4l2Source, MissingDeviceNamesPathAndStep) {
  const std::string e = start_error("/dev/video-does-not-exist");
  EXPECT_NE(e.find("/dev/video-does-not-exist: stat: No such file"), std::string::npos) << e;
}

TEST(V4l2Source, RegularFileIsNotACamera) {
  const std::string path = testing::TempDir() + "/not-a-camera";
  std::ofstream(path) << "x";
  const std::string e = start_error(path);
  EXPECT_NE(e.find("not a character device"), std::string::npos) << e;
}

TEST(V4l2Source, CharacterDeviceWithoutV4l2IsRefused) {
  const std::string e = start_error("/dev/null");
  EXPECT_NE(e.find("/dev/null: VIDIOC_QUERYCAP"), std::string::npos) << e;
}

TEST(V4l2Source, NotStartedReportsDeviceLost) {
  capture::V4l2Source s(config::default_capture(640, 480));
  capture::FrameView v;
  EXPECT_EQ(s.dequeue(v), capture::CaptureStatus::device_lost);
  EXPECT_EQ(s.wait(std::chrono::milliseconds(1)), capture::CaptureStatus::device_lost);
  EXPECT_FALSE(s.requeue(0));
}
