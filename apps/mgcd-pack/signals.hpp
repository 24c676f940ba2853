#pragma once
// Stopping a run cleanly: SIGINT and SIGTERM only set a flag, which the step loop reads after
// each step (then it writes a checkpoint, flushes the series and exits 128 + signal). A second
// signal of the same kind takes the default action (the handlers are one-shot), so a run stuck
// writing can still be stopped.

namespace mgcd::apps {

/// Installs the one-shot handlers for SIGINT and SIGTERM, and ignores SIGXFSZ (a file-size
/// limit then fails the write, which stops the run with its error, instead of killing it).
void install_stop_handlers();
/// The signal received since install_stop_handlers() (0: none). Async-signal-safe to set.
[[nodiscard]] int stop_signal() noexcept;

}  // namespace mgcd::apps
