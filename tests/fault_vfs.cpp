#include "fault_vfs.hpp"

#include <sqlite3.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <mutex>

namespace faultvfs {

namespace {

std::atomic<long> g_left{-1};  // writes left before failing; -1: never fail
std::atomic<long> g_writes{0};
std::atomic<int> g_code{SQLITE_FULL};
std::atomic<bool> g_kill{false};
sqlite3_vfs* g_real = nullptr;
sqlite3_vfs g_vfs;
sqlite3_io_methods g_methods;

struct File {
  const sqlite3_io_methods* methods;  // must come first: this is an sqlite3_file
  sqlite3_file* real;
};

sqlite3_file* Real(sqlite3_file* f) { return reinterpret_cast<File*>(f)->real; }

bool Trip() {
  ++g_writes;
  long left = g_left.load();
  if (left < 0) return false;
  if (left == 0) {
    if (g_kill) raise(SIGKILL);
    return true;
  }
  g_left.compare_exchange_strong(left, left - 1);
  return false;
}

int Close(sqlite3_file* f) { return Real(f)->pMethods->xClose(Real(f)); }
int Read(sqlite3_file* f, void* b, int n, sqlite3_int64 o) {
  return Real(f)->pMethods->xRead(Real(f), b, n, o);
}
int Write(sqlite3_file* f, const void* b, int n, sqlite3_int64 o) {
  return Trip() ? g_code.load() : Real(f)->pMethods->xWrite(Real(f), b, n, o);
}
int Truncate(sqlite3_file* f, sqlite3_int64 s) {
  return Trip() ? g_code.load() : Real(f)->pMethods->xTruncate(Real(f), s);
}
int Sync(sqlite3_file* f, int flags) {
  return Trip() ? g_code.load() : Real(f)->pMethods->xSync(Real(f), flags);
}
int FileSize(sqlite3_file* f, sqlite3_int64* s) { return Real(f)->pMethods->xFileSize(Real(f), s); }
int Lock(sqlite3_file* f, int l) { return Real(f)->pMethods->xLock(Real(f), l); }
int Unlock(sqlite3_file* f, int l) { return Real(f)->pMethods->xUnlock(Real(f), l); }
int CheckReserved(sqlite3_file* f, int* r) {
  return Real(f)->pMethods->xCheckReservedLock(Real(f), r);
}
int FileControl(sqlite3_file* f, int op, void* a) {
  return Real(f)->pMethods->xFileControl(Real(f), op, a);
}
int SectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
int DeviceChar(sqlite3_file* f) { return Real(f)->pMethods->xDeviceCharacteristics(Real(f)); }
int ShmMap(sqlite3_file* f, int r, int s, int e, void volatile** p) {
  return Real(f)->pMethods->xShmMap(Real(f), r, s, e, p);
}
int ShmLock(sqlite3_file* f, int o, int n, int fl) {
  return Real(f)->pMethods->xShmLock(Real(f), o, n, fl);
}
void ShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
int ShmUnmap(sqlite3_file* f, int d) { return Real(f)->pMethods->xShmUnmap(Real(f), d); }
int Fetch(sqlite3_file* f, sqlite3_int64 o, int n, void** p) {
  return Real(f)->pMethods->xFetch(Real(f), o, n, p);
}
int Unfetch(sqlite3_file* f, sqlite3_int64 o, void* p) {
  return Real(f)->pMethods->xUnfetch(Real(f), o, p);
}

int Open(sqlite3_vfs*, const char* name, sqlite3_file* f, int flags, int* out) {
  File* file = reinterpret_cast<File*>(f);
  file->real = reinterpret_cast<sqlite3_file*>(file + 1);
  const int rc = g_real->xOpen(g_real, name, file->real, flags, out);
  file->methods = (rc == SQLITE_OK && file->real->pMethods) ? &g_methods : nullptr;
  return rc;
}
int Delete(sqlite3_vfs*, const char* n, int s) { return g_real->xDelete(g_real, n, s); }
int Access(sqlite3_vfs*, const char* n, int f, int* r) { return g_real->xAccess(g_real, n, f, r); }
int FullPath(sqlite3_vfs*, const char* n, int size, char* out) {
  return g_real->xFullPathname(g_real, n, size, out);
}
int Randomness(sqlite3_vfs*, int n, char* out) { return g_real->xRandomness(g_real, n, out); }
int Sleep(sqlite3_vfs*, int us) { return g_real->xSleep(g_real, us); }
int CurrentTime(sqlite3_vfs*, double* t) { return g_real->xCurrentTime(g_real, t); }
int LastError(sqlite3_vfs*, int n, char* b) { return g_real->xGetLastError(g_real, n, b); }
int CurrentTime64(sqlite3_vfs*, sqlite3_int64* t) { return g_real->xCurrentTimeInt64(g_real, t); }

}  // namespace

const char* Name() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_real = sqlite3_vfs_find(nullptr);
    g_methods = {3,       Close,      Read,          Write,       Truncate,   Sync,       FileSize,
                 Lock,    Unlock,     CheckReserved, FileControl, SectorSize, DeviceChar, ShmMap,
                 ShmLock, ShmBarrier, ShmUnmap,      Fetch,       Unfetch};
    std::memset(&g_vfs, 0, sizeof g_vfs);
    g_vfs.iVersion = 2;
    g_vfs.szOsFile = static_cast<int>(sizeof(File)) + g_real->szOsFile;
    g_vfs.mxPathname = g_real->mxPathname;
    g_vfs.zName = "bridgemc-faulty";
    g_vfs.xOpen = Open;
    g_vfs.xDelete = Delete;
    g_vfs.xAccess = Access;
    g_vfs.xFullPathname = FullPath;
    g_vfs.xRandomness = Randomness;
    g_vfs.xSleep = Sleep;
    g_vfs.xCurrentTime = CurrentTime;
    g_vfs.xGetLastError = LastError;
    g_vfs.xCurrentTimeInt64 = CurrentTime64;
    sqlite3_vfs_register(&g_vfs, 0);
  });
  return g_vfs.zName;
}

void FailAfter(long writes, int code) {
  g_kill = false;
  g_code = code;
  g_writes = 0;
  g_left = writes;
}

void KillAfter(long writes) {
  FailAfter(writes, SQLITE_IOERR_WRITE);
  g_kill = true;
}

void Disarm() {
  g_kill = false;
  g_left = -1;
  g_writes = 0;
}

long Writes() { return g_writes.load(); }

}  // namespace faultvfs
