// File I/O at formbench's edges: every output file is written through write_file_atomic, every
// input file is read through read_input_file. One mechanism for the whole toolkit.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

namespace formbench {

// Input files (instances, scenes, weights, run records, tolerance files, trajectories, ...)
// larger than this are refused with one line, so `/dev/zero` or a runaway file never exhausts
// memory: 64 MiB, far above any real input (a 200-robot scene is ~20 KB, weights ~1 MB).
constexpr std::uintmax_t kMaxInputFileBytes = 64ull << 20;

// Streams the file's content into path atomically and durably: a uniquely named temporary file
// in path's directory receives what `write` puts into the stream, is fsync'd, renamed over path,
// and the directory is fsync'd. A crash or kill at any point leaves either the old file or the
// complete new one; an exception from `write` (rethrown) or a failed write (InputError naming
// path) leaves path untouched and no temporary file behind. A target that exists and is not a
// regular file (device node such as /dev/null, FIFO, directory, symlink) is refused with
// InputError before anything is written: it is never replaced. Safe to call from several
// threads for different paths.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
// The same for a string already in memory.
void write_file_atomic(const std::string& path, const std::string& text);

// Checks that path can be an output of write_file_atomic, before the work that produces it
// starts: it is absent or a regular file (not a device, FIFO, directory or symlink), and its
// directory exists and is writable. Throws InputError("<path>: <problem>") otherwise.
void check_output_path(const std::string& path);

// Reads a whole input file. Refuses with one line naming path: a missing or unreadable file, a
// directory, a non-regular file (device such as /dev/zero, FIFO, socket), and a file larger
// than max_bytes.
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace formbench
