#pragma once
// `onestack scenario run FILE... | DIR`: closed-loop runs on the embedded simulator.
#include <iosfwd>

namespace onestack::cli {
int scenario_main(int argc, char** argv, std::ostream& out, std::ostream& err);
}
