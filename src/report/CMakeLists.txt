ns_add_layer(report DEPS needlesteer::store needlesteer::mesh needlesteer::nn yaml-cpp::yaml-cpp OpenCV::imgcodecs OpenCV::imgproc OpenCV::core)
