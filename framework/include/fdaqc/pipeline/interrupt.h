#pragma once
// Stopping a run cleanly on SIGINT (Ctrl-C) or SIGTERM (docs/reliability.md): the handler only
// records the signal; long loops (the pairwise engine) poll stop_requested() between work items,
// finish the item at hand, flush the journal and throw Interrupted. The run folder then records
// status "interrupted" and `--resume` continues from the journal. A second signal ends the
// process at once (the default action), for a run that does not poll.
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

/// The run stopped at a SIGINT/SIGTERM before its work was done; what() says how far it got.
/// Not an input error: the CLI exits with 130 for it.
class Interrupted : public Error {
 public:
  using Error::Error;
};

/// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived after install_stop_handlers().
bool stop_requested();
/// "SIGINT", "SIGTERM", or "" if no signal arrived.
std::string stop_signal_name();

}  // namespace fdaqc
