#include "store.h"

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

std::string join_path(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace formbench::bench
