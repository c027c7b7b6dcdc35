#include "output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "bridgemc/config_error.hpp"
#include "bridgemc/input_file.hpp"
#include "study_file.hpp"

namespace bridgemc::study {

OutputFile::OutputFile(const std::string& path, const std::string& option) {
  // Invariant 1.
  path_ = storage::ResolvePath(path, option);
  if (const std::string input = InputConflict(path_, path); !input.empty())
    throw ConfigError(option,
                      input + " of this command; bridgemc writes no output over its inputs");
  if (const std::string conflict = storage::OutputConflict(path_, /*database_allowed=*/false);
      !conflict.empty())
    throw ConfigError(option, conflict);
  // Invariant 2: a temporary file beside it, made by mkstemp (never an existing file).
  const std::filesystem::path p(path_);
  std::string leaf = p.filename().string();  // ".<name>.XXXXXX", built in steps (GCC 12's
  leaf.insert(0, 1, '.');                    // -Wrestrict on "." + std::string)
  leaf += ".XXXXXX";
  std::string name = (p.parent_path() / leaf).string();
  const int fd = mkstemp(name.data());
  if (fd < 0) throw FileError(option + ": cannot write \"" + path + "\": " + std::strerror(errno));
  // The mode fopen would give: 0666 less the umask.
  const mode_t mask = umask(0);
  umask(mask);
  if (fchmod(fd, 0666 & ~mask) != 0) {
  }
  file_ = fdopen(fd, "w");
  if (!file_) {
    ::close(fd);
    ::unlink(name.c_str());
    throw FileError(option + ": cannot write \"" + path + "\": " + std::strerror(errno));
  }
  temporary_ = name;
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

void OutputFile::Commit() {
  std::FILE* f = file_;
  file_ = nullptr;
  const bool written = std::fflush(f) == 0 && !std::ferror(f) && fsync(fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !written)
    throw FileError(path_ + ": write failed: " + std::strerror(written ? errno : err));
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
    throw FileError(path_ + ": cannot put the written file in place: " + std::strerror(errno));
  temporary_.clear();
}

}  // namespace bridgemc::study
