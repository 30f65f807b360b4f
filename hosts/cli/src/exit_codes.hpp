// Exit codes of the delone CLI (documented in hosts/cli/README.md).
#pragma once

#include <delone/delone.h>

namespace delone::cli {

enum ExitCode : int {
  kOk = 0,
  kInternal = 1,    // a bug: an internal error in the engine or a plugin
  kUsage = 2,       // bad command line: unknown command, option, operation or parameter
  kBadInput = 3,    // an input file is missing, malformed or of an unsupported kind
  kFailed = 4,      // the operation ran and could not produce a result
  kOutput = 5,      // the output or report could not be written
  kPlugin = 6,      // no plugin provides what was asked, or a plugin was refused (ABI)
  kCancelled = 130, // Ctrl-C (SIGINT) or SIGTERM
};

// The exit code for a failed engine call, by what failed.
int exit_code_for(delone_status status, bool writing_output = false);

} // namespace delone::cli
