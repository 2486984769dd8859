seamtrack_tool(seam-render SOURCES main.cpp
  DEPS seamtrack_sim CLI11::CLI11 OpenCV::core OpenCV::imgproc OpenCV::imgcodecs)
