#pragma once
// The git revision this binary was built from (src/app/revision.cmake writes its definition at
// every build): 12 hex digits, "-dirty" appended when tracked files differ from that commit,
// "unknown" outside a git tree.
#include <string>

namespace runout::app {

std::string git_revision();

}  // namespace runout::app
