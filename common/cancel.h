// Cooperative cancellation: Ctrl-C (SIGINT) or SIGTERM sets a flag that long loops poll, so a run can
// write its checkpoint and stop cleanly. A second Ctrl-C ends the process at once.
#pragma once

namespace pavetwin {

// Installs the SIGINT/SIGTERM handlers (idempotent).
void install_interrupt_handler();
// True once an interrupt arrived or request_cancel() was called.
bool cancel_requested();
void request_cancel();
// Clears the flag (tests, or a driver that handled the stop and goes on).
void reset_cancel();

}  // namespace pavetwin
