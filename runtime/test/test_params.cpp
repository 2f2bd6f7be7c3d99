#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>

#include "onestack/runtime/params.hpp"
#include "onestack/runtime/pipeline_config.hpp"

using namespace onestack::runtime;

namespace {
ParamSchema schema() {
  ParamSchema s;
  s.add_double("speed", 5.0, "m/s", "target speed", 0.0, 30.0)
      .add_int("count", 3, "", "how many", 1, 10)
      .add_bool("enabled", true, "on/off")
      .add_string("mode", "fast", "mode", {"fast", "slow"})
      .add_double_list("gains", {1.0, 2.0}, "", "gains")
      .add_string_list("names", {}, "names");
  return s;
}

std::string error_of(const std::string& yaml) {
  try {
    Params::from_yaml(schema(), load_yaml_string(yaml, "p.yaml"), "p.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("defaults fill every key") {
  Params p = Params::from_yaml(schema(), YAML::Node(), "x.yaml");
  CHECK(p.get_double("speed") == 5.0);
  CHECK(p.get_int("count") == 3);
  CHECK(p.get_bool("enabled"));
  CHECK(p.get_string("mode") == "fast");
  CHECK(p.get<std::vector<double>>("gains") == std::vector<double>{1.0, 2.0});
}

TEST_CASE("values are parsed by type") {
  Params p = Params::from_yaml(schema(), load_yaml_string("speed: 7\ncount: 4\nenabled: false\nmode: slow\ngains: [3, 4.5]\nnames: [a, b]", "p.yaml"), "p.yaml");
  CHECK(p.get_double("speed") == 7.0);
  CHECK(p.get_int("count") == 4);
  CHECK_FALSE(p.get_bool("enabled"));
  CHECK(p.get_string("mode") == "slow");
  CHECK(p.get<std::vector<double>>("gains") == std::vector<double>{3.0, 4.5});
  CHECK(p.get<std::vector<std::string>>("names") == std::vector<std::string>{"a", "b"});
}

TEST_CASE("bad parameters fail with file:line:column and a reason") {
  CHECK(error_of("speed: 5\nsped: 3\n") == "p.yaml:2:1: unknown parameter 'sped' (known: speed, count, enabled, mode, gains, names)");
  CHECK(error_of("speed: fast\n").rfind("p.yaml:1:8: parameter 'speed': 'fast' is not a valid number", 0) == 0);
  CHECK(error_of("speed: 31\n") == "p.yaml:1:8: parameter 'speed' = 31 m/s is out of range [0, 30]");
  CHECK(error_of("count: 2.5\n").rfind("p.yaml:1:8: parameter 'count': '2.5' is not a valid integer", 0) == 0);
  CHECK(error_of("enabled: maybe\n") == "p.yaml:1:10: parameter 'enabled' must be true or false");
  CHECK(error_of("mode: medium\n") == "p.yaml:1:7: parameter 'mode': 'medium' is not one of fast, slow");
  CHECK(error_of("gains: 3\n") == "p.yaml:1:8: parameter 'gains' must be a list of numbers");
  CHECK(error_of("gains: [1, x]\n").rfind("p.yaml:1:12:", 0) == 0);
  CHECK(error_of("[1, 2]\n") == "p.yaml:1:1: 'params' must be a map of parameter names to values");
  CHECK(error_of("speed: nan\n").find("not a valid number") != std::string::npos);
}

TEST_CASE("a schema refuses a duplicate declaration") {
  ParamSchema s;
  s.add_bool("a", true, "");
  CHECK_THROWS_AS(s.add_int("a", 1, "", ""), ConfigError);
}

TEST_CASE("integers are parsed as integers, exactly, over the whole 64-bit range") {
  ParamSchema s;
  s.add_int("big", 0, "", "no range").add_int("small", 5, "", "ranged", 1, 9007199254740992.0);
  auto parse = [&](const std::string& yaml) { return Params::from_yaml(s, load_yaml_string(yaml, "p.yaml"), "p.yaml"); };
  CHECK(parse("big: 9007199254740993").get_int("big") == 9007199254740993LL);  // 2^53 + 1: a double made it 2^53
  CHECK(parse("big: 9223372036854775807").get_int("big") == INT64_MAX);
  CHECK(parse("big: -9223372036854775808").get_int("big") == INT64_MIN);
  CHECK(parse("big: +7").get_int("big") == 7);
  auto error = [&](const std::string& yaml) {
    try {
      parse(yaml);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error("big: 9223372036854775808").find("beyond the 64-bit integer range") != std::string::npos);
  CHECK(error("big: 1e3").find("not a valid integer") != std::string::npos);
  CHECK(error("big: 0x10").find("not a valid integer") != std::string::npos);
  CHECK(error("big: ' 5'").find("not a valid integer") != std::string::npos);
  // The range is checked on the integer: 2^53 + 1 is above a max of 2^53.
  CHECK(error("small: 9007199254740993").find("out of range") != std::string::npos);
  CHECK(parse("small: 9007199254740992").get_int("small") == 9007199254740992LL);
}

TEST_CASE("a schema refuses a default outside its own range or choices") {
  ParamSchema s;
  CHECK_THROWS_WITH(s.add_int("n", 0, "", "", 1, 10), Catch::Contains("'n': its default 0 is outside"));
  CHECK_THROWS_WITH(s.add_double("x", 2.5, "", "", 0, 2), Catch::Contains("'x': its default"));
  CHECK_THROWS_WITH(s.add_string("m", "medium", "", {"fast", "slow"}), Catch::Contains("'m': its default"));
  CHECK_THROWS_WITH(s.add_int("r", 5, "", "", 9, 1), Catch::Contains("its range is empty"));
  CHECK(s.specs().empty());
  CHECK_NOTHROW(s.add_int("ok", 1, "", "", 1, 10));
}
