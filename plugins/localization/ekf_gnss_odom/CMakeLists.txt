find_package(Eigen3 REQUIRED NO_MODULE)
onestack_add_plugin(ekf_gnss_odom SOURCES src/ekf_gnss_odom.cpp LIBRARIES onestack::map onestack::vehicles Eigen3::Eigen)
