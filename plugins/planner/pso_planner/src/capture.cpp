#include "capture.hpp"

#include <stdexcept>

namespace onestack::pso {
namespace {

constexpr std::uint32_t kMagic = 0x43534f50;  // "PSOC"
constexpr std::uint32_t kVersion = 4;
constexpr std::uint64_t kMaxCount = 1u << 26;

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v, std::size_t n) {
  put<std::uint64_t>(o, n);
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}

struct Reader {
  std::istream& in;
  std::size_t index;
  std::streamoff left;  // bytes to the end of the stream: a count beyond them is refused before any allocation
  template <class T>
  T get() {
    T v{};
    if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) fail("truncated");
    left -= static_cast<std::streamoff>(sizeof v);
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    if (n > kMaxCount || static_cast<std::streamoff>(n * sizeof(T)) > left) fail("count " + std::to_string(n) + " beyond the file");
    left -= static_cast<std::streamoff>(n * sizeof(T));
    v.resize(n);
    if (n && !in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)))) fail("truncated");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("capture record " + std::to_string(index) + ": " + why);
  }
};

}  // namespace

void write_capture(std::ostream& out, const Limits& limits, const StartState& start, const Scene& s, const std::vector<double>* previous) {
  put(out, kMagic), put(out, kVersion);
  put(out, limits);
  put(out, start);
  put_vec(out, s.reference.stations(), s.reference.stations().size());
  put(out, s.reference.ds());
  put<std::uint64_t>(out, s.obstacle_count);
  for (std::size_t k = 0; k < s.obstacle_count; ++k) {
    const auto& o = s.obstacles[k];
    put_vec(out, o.centre, o.centre.size()), put_vec(out, o.heading, o.heading.size());
    put_vec(out, o.s, o.s.size()), put_vec(out, o.d, o.d.size());
    put_vec(out, o.along, o.along.size()), put_vec(out, o.across, o.across.size());
    put(out, o.half_length), put(out, o.half_width), put(out, o.radius), put(out, o.probability);
    put<std::uint8_t>(out, o.vulnerable), put(out, o.id);
  }
  put<std::uint8_t>(out, s.costmap != nullptr);
  if (s.costmap) {
    const auto& g = *s.costmap;
    put(out, g.resolution), put(out, g.width), put(out, g.height), put(out, g.origin.position.x), put(out, g.origin.position.y);
    put_vec(out, g.cells, g.cells.size());
  }
  put_vec(out, s.lethal_begin, s.lethal_begin.size()), put_vec(out, s.lethal_d, s.lethal_d.size());
  put<std::uint8_t>(out, s.has_stop), put(out, s.stop_s);
  put_vec(out, s.previous, s.previous_count);
  put(out, s.ego);
  put<std::uint64_t>(out, s.start_station), put(out, s.start_area_violation);
  static const std::vector<double> none;
  put_vec(out, previous ? *previous : none, previous ? previous->size() : 0);
}

bool read_capture(std::istream& in, Capture& c, std::size_t index) {
  if (in.peek() == std::char_traits<char>::eof()) return false;
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(here);
  Reader r{in, index, end - here};
  if (r.get<std::uint32_t>() != kMagic) r.fail("not a planning capture (magic)");
  if (r.get<std::uint32_t>() != kVersion) r.fail("unknown version");
  c.limits = r.get<Limits>();
  c.start = r.get<StartState>();
  std::vector<Station> st;
  r.get_vec(st);
  const double ds = r.get<double>();
  if (!(ds > 0.01 && ds < 10)) r.fail("station spacing out of range");
  for (const auto& t : st)
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.heading) || !std::isfinite(t.s) || !std::isfinite(t.left) ||
        !std::isfinite(t.right) || !std::isfinite(t.v_ref))
      r.fail("a station is not finite");
  c.scene.reference.assign(std::move(st), ds);
  const auto n = r.get<std::uint64_t>();
  if (n > 100000) r.fail("too many obstacles");
  c.scene.obstacles.resize(n);
  c.scene.obstacle_count = n;
  for (auto& o : c.scene.obstacles) {
    r.get_vec(o.centre), r.get_vec(o.heading), r.get_vec(o.s), r.get_vec(o.d), r.get_vec(o.along), r.get_vec(o.across);
    const std::size_t n = o.centre.size();
    if (n == 0 || o.heading.size() != n || o.s.size() != n || o.d.size() != n || o.along.size() != n || o.across.size() != n)
      r.fail("obstacle arrays of different lengths");
    o.half_length = r.get<double>(), o.half_width = r.get<double>(), o.radius = r.get<double>(), o.probability = r.get<double>();
    o.vulnerable = r.get<std::uint8_t>() != 0, o.id = r.get<std::uint64_t>();
  }
  c.scene.costmap = nullptr;
  if (r.get<std::uint8_t>()) {
    auto& g = c.costmap;
    g.resolution = r.get<double>(), g.width = r.get<std::uint32_t>(), g.height = r.get<std::uint32_t>();
    g.origin.position.x = r.get<double>(), g.origin.position.y = r.get<double>();
    r.get_vec(g.cells);
    if (!g.valid()) r.fail("unusable costmap");
    c.scene.costmap = &c.costmap;
  }
  r.get_vec(c.scene.lethal_begin), r.get_vec(c.scene.lethal_d);
  if (!c.scene.lethal_begin.empty() && (c.scene.lethal_begin.size() != c.scene.reference.stations().size() + 1 ||
                                        c.scene.lethal_begin.back() != c.scene.lethal_d.size()))
    r.fail("lethal cells do not match the reference");
  for (std::size_t k = 1; k < c.scene.lethal_begin.size(); ++k)
    if (c.scene.lethal_begin[k] < c.scene.lethal_begin[k - 1]) r.fail("lethal cell offsets not increasing");
  c.scene.has_stop = r.get<std::uint8_t>() != 0, c.scene.stop_s = r.get<double>();
  r.get_vec(c.scene.previous);
  c.scene.previous_count = c.scene.previous.size();
  c.scene.ego = r.get<EgoShape>();
  c.scene.start_station = r.get<std::uint64_t>(), c.scene.start_area_violation = r.get<double>();
  r.get_vec(c.previous);
  if (c.scene.reference.empty() || c.scene.start_station >= c.scene.reference.stations().size()) r.fail("reference empty or start outside it");
  return true;
}

}  // namespace onestack::pso
