#pragma once
// `onestack bag info|echo FILE.mcap` and `onestack replay FILE.mcap --pipeline P`
// (docs/recording.md).
#include <iosfwd>

namespace onestack::cli {
int bag_main(int argc, char** argv, std::ostream& out, std::ostream& err);
int replay_main(int argc, char** argv, std::ostream& out, std::ostream& err);
}  // namespace onestack::cli
