#include "store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formbench/lib/error.h"
#include "formbench/lib/io.h"

namespace formbench::bench {
void write_file_durably(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}

void make_directories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir + ": cannot create directory" + (ec ? " (" + ec.message() + ")" : ""));
}

std::string read_text_file(const std::string& path) { return read_input_file(path); }

bool file_exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

StudyLock::StudyLock(const std::string& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(dir + ": cannot open directory (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw StudyBusy(dir +
                      ": another formbench study is running in this directory; wait for "
                      "it to finish or choose another --out");
    throw InputError(dir + ": cannot lock directory (" + std::strerror(err) + ")");
  }
}

StudyLock::~StudyLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::string join_path(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace formbench::bench
