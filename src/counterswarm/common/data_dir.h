// Where a counterswarm binary finds its data (data/airframes/ today). The same binary works
// from the build tree, from an install prefix (`cmake --install`, README "Install") and
// after that prefix is moved: nothing absolute is needed except in the build tree.
#pragma once

#include <filesystem>

namespace counterswarm {

/// The data directory (it holds airframes/; an install also puts the presets in configs/),
/// the first of:
///  1. $COUNTERSWARM_DATA_DIR, when set and not empty;
///  2. <folder of the running binary>/../share/counterswarm (the install layout, from
///     CMake's CMAKE_INSTALL_BINDIR and CMAKE_INSTALL_DATADIR), when it holds airframes/;
///  3. the source tree's data/, when the running binary lies in the build tree it was
///     built in (build/release/counterswarm, the test executables);
///  4. else the install-layout path of 2, so that errors name where data was expected.
std::filesystem::path DataDir();

}  // namespace counterswarm
