// File helpers of the harness: durable atomic writes for per-run files, directories, reads.
#pragma once

#include <string>
#include <vector>

namespace formbench::bench {

// Writes text to path atomically and durably: a uniquely named temporary file in the same
// directory, fsync'd, renamed over path, then the directory fsync'd. A crash or kill at any
// point leaves either the old file or the complete new one. Safe to call from several threads
// for different paths. Throws InputError naming path on failure.
void write_file_durably(const std::string& path, const std::string& text);

// Creates dir and its parents when missing; throws InputError naming dir on failure.
void make_directories(const std::string& dir);

// Whole file as a string; throws InputError naming path when unreadable.
std::string read_text_file(const std::string& path);

bool file_exists(const std::string& path);

// dir + "/" + name without doubling the separator.
std::string join_path(const std::string& dir, const std::string& name);

}  // namespace formbench::bench
