#pragma once
// `onestack lidar segment | bench`: the LiDAR pipeline's ground and clusters on KITTI-format scans.
#include <iosfwd>

namespace onestack::cli {

int lidar_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace onestack::cli
