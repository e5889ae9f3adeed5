#pragma once

#include <filesystem>

/// Where pilesafe finds the data it ships: the DDS profiles, the default support model and the
/// IDL text (docs/operations.md, "Files").
namespace pilesafe {

/// The folder that holds `dds/pilesafe_qos.xml`, `models/` and `idl/`. In order:
///  1. the environment variable PILESAFE_DATA_DIR, when set (it must then hold the profiles);
///  2. `share/pilesafe` beside the running program's `bin` folder or one of its ancestors: the
///     installed layout (`/usr/bin/pilesafed` → `/usr/share/pilesafe`), and the build tree, where
///     the build makes `<build>/share/pilesafe` point at the sources' data.
/// Nothing of the source tree is compiled in. Throws InputError naming every place looked at
/// when none holds the profiles. Thread-safe; the answer is computed once.
const std::filesystem::path& DataDir();

}  // namespace pilesafe
