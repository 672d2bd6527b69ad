#pragma once
// Flattens OMG IDL `#include` directives into one self-contained text, as MCAP's "omgidl" schema
// encoding needs: the schema record carries one text, and Foxglove's omgidl parser resolves no
// includes. Each file is inserted once, where it is first included (our IDL files have no include
// guards, and a repeated definition would be an error for the parser).
#include <functional>
#include <optional>
#include <string>

#include "roamer/core/status.h"

namespace roamer::mcap {

/// Returns the text of an IDL file by the name used in `#include "name"`, or nullopt.
using IdlLoader = std::function<std::optional<std::string>(const std::string& name)>;

/// The text of `root` with every `#include "x"` / `#include <x>` line replaced by the flattened
/// text of x (once per file). Errors: a file the loader does not know (naming the includer), an
/// include cycle, a malformed directive.
Result<std::string> ResolveIdlIncludes(const std::string& root, const IdlLoader& load);

/// Loader reading `<dir>/<name>` from disk.
IdlLoader DirectoryIdlLoader(const std::string& dir);

}  // namespace roamer::mcap
