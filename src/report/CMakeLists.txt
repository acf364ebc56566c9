ns_add_layer(report DEPS needlesteer::store yaml-cpp::yaml-cpp OpenCV::imgcodecs OpenCV::imgproc OpenCV::core)
