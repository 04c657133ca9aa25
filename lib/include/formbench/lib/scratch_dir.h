// A private scratch directory for the files a child process reads and writes (CBC's and
// esolver's models and solutions, the HiGHS script): created under /tmp with a unique name
// (mkdtemp), removed with everything in it when the object goes. Implemented in io.cc, beside
// the toolkit's other file handling.
#pragma once

#include <string>

namespace formbench {

class ScratchDir {
 public:
  // prefix names the directory (/tmp/<prefix>XXXXXX); ok() is false when it cannot be created.
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  bool ok() const { return !path_.empty(); }
  const std::string& path() const { return path_; }
  // path() + "/" + name.
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace formbench
