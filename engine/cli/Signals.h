#pragma once
// How the command line ends: the process's stop source, which SIGINT and
// SIGTERM trip (the library only ever sees its tokens), and the plugin call
// policy that ends the process when a plugin callback overruns its limit.
#include "taws/core/StopToken.h"
#include "taws/plugins/PluginHost.h"

namespace taws::cli {

// The process's stop source (created on first use).
const StopSource& process_stop();

// From here on the first SIGINT / SIGTERM asks the run to stop (it writes
// what it has and exits with kExitInterrupted); a second one, should the run
// not have stopped yet, ends the process at once with the same status.
void install_stop_signals();

// A plugin callback over `limit` seconds: the message on stderr and the
// process ends with kExitPluginOverrun (the plugin's thread cannot be
// stopped, and outputs are written atomically, so nothing is half-written).
PluginCallPolicy exiting_call_policy(double limit);

}  // namespace taws::cli
