// What a binary was built from, so that every result it writes can name it: the version, the
// git commit (with "-modified" when the work tree differed from it) and the compiler flags.
#pragma once

#include <string>

namespace multigrain {

struct BuildInfo {
  std::string version;
  std::string commit;
  std::string flags;  // build type, compiler, its flags and the project's build options
};

const BuildInfo& build_info();

}  // namespace multigrain
