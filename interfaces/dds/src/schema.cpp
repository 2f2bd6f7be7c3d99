#include "onestack/dds/schema.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace onestack::dds {

namespace detail {
extern const std::pair<std::string_view, std::string_view> kMsgTexts[];
extern const std::size_t kMsgTextCount;
}  // namespace detail

namespace {

std::string_view msg_text(std::string_view pkg_type) {
  for (std::size_t i = 0; i < detail::kMsgTextCount; ++i)
    if (detail::kMsgTexts[i].first == pkg_type) return detail::kMsgTexts[i].second;
  return {};
}

bool primitive(std::string_view t) {
  static const std::set<std::string_view> kPrimitives = {
      "bool",  "byte",   "char",   "float32", "float64", "int8",   "uint8",  "int16",
      "uint16", "int32", "uint32", "int64",   "uint64",  "string", "wstring"};
  return kPrimitives.count(t) > 0;
}

// The non-primitive field types of a .msg text, as "pkg/Type", in order.
std::vector<std::string> used_types(std::string_view text, std::string_view pkg) {
  std::vector<std::string> out;
  std::istringstream in{std::string(text)};
  std::string line;
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string type;
    if (!(words >> type)) continue;
    if (const auto b = type.find_first_of("[<"); b != std::string::npos) type.resize(b);  // arrays, bounds
    if (primitive(type)) continue;  // string<=N and T[<=N] were cut to string / T above
    if (type.find('/') == std::string::npos) type = std::string(pkg) + "/" + type;
    if (const auto m = type.find("/msg/"); m != std::string::npos) type.erase(m, 4);
    out.push_back(type);
  }
  return out;
}

}  // namespace

std::string ros2msg_schema(std::string_view ros_name) {
  std::string top(ros_name);
  if (const auto m = top.find("/msg/"); m != std::string::npos) top.erase(m, 4);  // pkg/Type
  const auto root = msg_text(top);
  if (root.empty()) throw std::invalid_argument("no .msg text for " + std::string(ros_name) + " (interfaces/dds/msg)");
  std::string schema(root);
  std::vector<std::string> done{top};
  std::function<void(const std::string&, std::string_view)> add = [&](const std::string& name, std::string_view text) {
    const std::string pkg = name.substr(0, name.find('/'));
    for (const auto& used : used_types(text, pkg)) {
      if (std::find(done.begin(), done.end(), used) != done.end()) continue;
      const auto t = msg_text(used);
      if (t.empty())
        throw std::invalid_argument("no .msg text for " + used + ", used by " + name + " (interfaces/dds/msg)");
      done.push_back(used);
      if (!schema.empty() && schema.back() != '\n') schema += '\n';
      schema += std::string(80, '=') + "\nMSG: " + used + "\n" + std::string(t);
      add(used, t);
    }
  };
  add(top, root);
  return schema;
}

CdrCodec::CdrCodec(const TypeInfo& type) : type_(type), pubsub_(type.make_type()) {}
CdrCodec::~CdrCodec() = default;

bool CdrCodec::encode(const void* sample, std::vector<std::uint8_t>& out) {
  void* s = const_cast<void*>(sample);  // Fast DDS's API is not const; serialize only reads
  const std::uint32_t size = pubsub_->getSerializedSizeProvider(s)();
  if (payload_.max_size < size) payload_.reserve(size);
  payload_.length = 0;
  payload_.pos = 0;
  if (!pubsub_->serialize(s, &payload_)) {
    reason_ = "the " + std::string(type_.ros_name) + " sample does not serialize";
    return false;
  }
  out.assign(payload_.data, payload_.data + payload_.length);
  return true;
}

bool CdrCodec::decode(const std::uint8_t* data, std::size_t size, void* sample) {
  if (size > 0xFFFFFFFFu) {
    reason_ = "sample larger than 4 GiB";
    return false;
  }
  if (payload_.max_size < size) payload_.reserve(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload_.data, data, size);
  payload_.length = static_cast<std::uint32_t>(size);
  payload_.pos = 0;
  if (!pubsub_->deserialize(&payload_, sample)) {
    reason_ = std::to_string(size) + " bytes do not decode as " + std::string(type_.ros_name);
    return false;
  }
  return true;
}

void* CdrCodec::new_sample() { return pubsub_->createData(); }
void CdrCodec::delete_sample(void* sample) { pubsub_->deleteData(sample); }

}  // namespace onestack::dds
