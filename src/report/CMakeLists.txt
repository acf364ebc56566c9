ns_add_layer(report DEPS needlesteer::store OpenCV::imgcodecs OpenCV::imgproc OpenCV::core)
