seamtrack_tool(seam-extract SOURCES main.cpp
  DEPS seamtrack_vision seamtrack_config CLI11::CLI11 OpenCV::imgcodecs OpenCV::imgproc)
