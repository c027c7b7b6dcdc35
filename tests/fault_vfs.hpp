// A SQLite VFS that forwards to the default one and makes writes fail after N calls: the
// storage tests' way of filling the disk or pulling the file from under a running study.
#pragma once

namespace faultvfs {

// Registers the VFS under this name (once; not as the default).
const char* Name();
// The next `writes` writes (xWrite, xTruncate, xSync) succeed, every one after fails with `code`
// (SQLITE_FULL, SQLITE_READONLY, SQLITE_IOERR_WRITE, ...) until Disarm().
void FailAfter(long writes, int code);
void Disarm();
// As FailAfter, but the process kills itself (SIGKILL) at the failing write: a crash at that
// exact moment, for tests that fork a child to die there.
void KillAfter(long writes);
// Writes seen since the last FailAfter / Disarm.
long Writes();

}  // namespace faultvfs
