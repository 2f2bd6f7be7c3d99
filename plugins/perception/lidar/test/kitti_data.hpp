#pragma once
// The real KITTI scans in ../shared/data/kitti (never copied into the repository) and the
// scoring rules of its README.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace onestack::lidar::test {

inline std::filesystem::path kitti_dir() { return std::filesystem::path(ONESTACK_SOURCE_DIR) / ".." / "shared" / "data" / "kitti"; }

inline std::vector<std::uint32_t> read_labels(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("cannot open " + f.string());
  const auto size = static_cast<std::size_t>(in.tellg());
  std::vector<std::uint32_t> v(size / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(size));
  return v;
}

inline bool is_ground_class(std::uint32_t sem) { return sem == 40 || sem == 44 || sem == 48 || sem == 49 || sem == 60 || sem == 72; }

// Precision, recall, F1 (percent) over the ground class, "without vegetation": points called
// ground that are labelled unlabeled (0), outlier (1) or vegetation (70) are no false positives.
struct GroundScore {
  double precision = 0, recall = 0, f1 = 0;
};
inline GroundScore score_ground(const std::vector<std::uint8_t>& ground, const std::vector<std::uint32_t>& labels) {
  double tp = 0, fp = 0, fn = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::uint32_t sem = labels[i] & 0xFFFF;
    const bool truth = is_ground_class(sem);
    if (ground[i] && truth) ++tp;
    else if (ground[i] && !(sem == 0 || sem == 1 || sem == 70)) ++fp;
    else if (!ground[i] && truth) ++fn;
  }
  GroundScore s;
  s.precision = 100 * tp / std::max(1.0, tp + fp);
  s.recall = 100 * tp / std::max(1.0, tp + fn);
  s.f1 = 2 * s.precision * s.recall / std::max(1e-9, s.precision + s.recall);
  return s;
}

}  // namespace onestack::lidar::test
