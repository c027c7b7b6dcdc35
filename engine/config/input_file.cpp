#include "bridgemc/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <utility>

#include "bridgemc/config_error.hpp"

namespace bridgemc {

namespace {

struct InputFiles {
  std::mutex mutex;
  std::vector<std::pair<FileIdentity, std::string>> files;
};

InputFiles& Inputs() {
  static InputFiles inputs;
  return inputs;
}

void Record(const FileIdentity& id, const std::string& path) {
  InputFiles& in = Inputs();
  std::lock_guard<std::mutex> lock(in.mutex);
  for (const auto& f : in.files)
    if (f.first == id) return;
  in.files.emplace_back(id, path);
}

// What a file that is not a regular one is, for the message.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string Mib(std::size_t bytes) {
  return bytes >= (1u << 20) ? std::to_string(bytes >> 20) + " MiB"
                             : std::to_string(bytes) + " bytes";
}

}  // namespace

std::string ReadInputFile(const std::string& path, const std::string& field,
                          std::size_t max_bytes) {
  const std::string who = field.empty() ? path : field;
  const std::string quoted = field.empty() ? "" : "\"" + path + "\": ";
  auto fail = [&](const std::string& why) { throw ConfigError(who, quoted + why); };
  if (path.empty()) fail("an empty file name");
  // Invariant 1: O_NONBLOCK, so that a FIFO is refused below instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    const std::string why = errno == ENOENT ? "no such file" : std::strerror(errno);
    if (field.empty()) fail("cannot open file (" + why + ")");
    throw ConfigError(field, "cannot read \"" + path + "\" (" + why + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (fstat(fd, &st) != 0) fail(std::string("cannot read file (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    fail(std::string("is ") + KindOf(st.st_mode) + ", not a regular file; bridgemc reads files");
  // Invariant 2: refused by its size before anything is read, and never read past the bound.
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    fail("is larger than " + Mib(max_bytes) + " (" + std::to_string(st.st_size) + " bytes)");
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(std::string("cannot read file (") + std::strerror(errno) + ")");
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
    if (got > max_bytes) fail("is larger than " + Mib(max_bytes) + " (it grew while read)");
    if (got == text.size()) text.resize(std::min(max_bytes + 1, 2 * text.size() + 1), '\0');
  }
  text.resize(got);
  Record({static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)},
         path);
  return text;
}

bool IdentityOf(const std::string& path, FileIdentity* id) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  *id = {static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)};
  return true;
}

bool IsInputFile(const FileIdentity& id, std::string* path) {
  InputFiles& in = Inputs();
  std::lock_guard<std::mutex> lock(in.mutex);
  for (const auto& f : in.files) {
    if (f.first == id) {
      if (path) *path = f.second;
      return true;
    }
  }
  return false;
}

std::string InputConflict(const std::string& path, const std::string& given) {
  FileIdentity id;
  std::string input;
  if (!IdentityOf(path, &id) || !IsInputFile(id, &input)) return "";
  std::string what = "\"" + given + "\" is ";
  if (input != given) what += "\"" + input + "\", ";
  return what + "an input";
}

void RecordInputFile(const std::string& path) {
  FileIdentity id;
  if (IdentityOf(path, &id)) Record(id, path);
}

}  // namespace bridgemc
