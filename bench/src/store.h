// File helpers of the harness: durable atomic writes for per-run files, directories, reads.
#pragma once

#include <string>
#include <vector>

namespace formbench::bench {

// write_file_atomic of formbench/lib/io.h: a uniquely named temporary file in the same
// directory, fsync'd, renamed over path, then the directory fsync'd; never replaces a
// non-regular file. Throws InputError naming path on failure.
void write_file_durably(const std::string& path, const std::string& text);

// Creates dir and its parents when missing; throws InputError naming dir on failure.
void make_directories(const std::string& dir);

// Whole file as a string (read_input_file of formbench/lib/io.h: size cap, regular files only);
// throws InputError naming path when unreadable.
std::string read_text_file(const std::string& path);

bool file_exists(const std::string& path);

// dir + "/" + name without doubling the separator.
std::string join_path(const std::string& dir, const std::string& name);

}  // namespace formbench::bench
