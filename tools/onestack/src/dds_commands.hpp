#pragma once
// The external tools: topics / echo / monitor / send. Separate processes that see the
// stack only through DDS (a running pipeline with the dds_bridge component).
#include <iosfwd>

namespace onestack::cli {

int dds_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace onestack::cli
